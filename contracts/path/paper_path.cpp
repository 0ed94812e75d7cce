#include "contracts/path/paper_path.hpp"

namespace hitch::reference {

Path paper_path() { return Path(PathStart{0.0, 0.0, 0.0}, kPaperSegments); }

}  // namespace hitch::reference
