#include "components/ocp/riccati_ipm.hpp"

namespace hitch::ocp {

template class RiccatiIpmSolver<6, 2>;
template class RiccatiIpmSolver<6, 1>;
template class RiccatiIpmSolver<3, 1>;
template class RiccatiIpmSolver<9, 2>;

}  // namespace hitch::ocp
