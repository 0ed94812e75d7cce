#include "components/ocp/sparse_ldl_ipm.hpp"

namespace hitch::ocp {

template class IpmQpSolver<6, 2, SparseLdlKkt<6, 2>>;
template class IpmQpSolver<6, 1, SparseLdlKkt<6, 1>>;
template class IpmQpSolver<3, 1, SparseLdlKkt<3, 1>>;
template class IpmQpSolver<9, 2, SparseLdlKkt<9, 2>>;

}  // namespace hitch::ocp
