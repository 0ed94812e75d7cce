#pragma once
// Reader of the reference OCP QPs (/work/shared/bench/ocp-qp-*.json, format
// "hitch.bench.ocp_qp/1": row-major matrices, stage N without input). Stage 0's state bounds
// must fix every state (idxbx = all, lbx = ubx): they become the fixed initial state. State
// bounds at later stages become hitch's soft state bounds (with the default penalties).
// Not for the control path: it allocates and parses text.
#include <optional>
#include <string>

#include "components/ocp/qp.hpp"

namespace hitch::ocp {

struct ReferenceQpFile {
  std::optional<OcpQp<6, 2>> qp;  // empty on error
  std::string error;              // why it is empty
};

ReferenceQpFile read_reference_qp_json(const std::string& path);
ReferenceQpFile parse_reference_qp_json(const std::string& text);

}  // namespace hitch::ocp
