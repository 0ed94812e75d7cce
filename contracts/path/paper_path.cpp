#include "contracts/path/paper_path.hpp"

namespace hitch::reference {

// The description is a constant that PathTest validates, so it is built without the check.
Path paper_path() { return Path(PathStart{0.0, 0.0, 0.0}, kPaperSegments); }

}  // namespace hitch::reference
