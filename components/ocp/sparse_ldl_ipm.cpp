#include "components/ocp/sparse_ldl_ipm.hpp"

namespace hitch::ocp {

template class SparseLdlIpmSolver<6, 2>;
template class SparseLdlIpmSolver<6, 1>;
template class SparseLdlIpmSolver<3, 1>;
template class SparseLdlIpmSolver<9, 2>;

}  // namespace hitch::ocp
