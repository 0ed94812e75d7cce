#include "components/ocp/riccati_ipm.hpp"

namespace hitch::ocp {

template class IpmQpSolver<6, 2, RiccatiRecursion<6, 2>>;
template class IpmQpSolver<6, 1, RiccatiRecursion<6, 1>>;
template class IpmQpSolver<3, 1, RiccatiRecursion<3, 1>>;
template class IpmQpSolver<9, 2, RiccatiRecursion<9, 2>>;

}  // namespace hitch::ocp
