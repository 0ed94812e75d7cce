#pragma once
// The reference QP backend: the same interior point method as RiccatiIpmSolver (ipm_core.hpp),
// with each Newton system solved as one sparse KKT system by SuiteSparse LDL
// (sparse_ldl_ipm_kkt.hpp). Slower than the Riccati recursion; it exists to cross-check it
// and for problem structures the recursion does not cover. Same calls (ipm_qp_solver.hpp).
#include "components/ocp/ipm_qp_solver.hpp"
#include "components/ocp/sparse_ldl_ipm_kkt.hpp"

namespace hitch::ocp {

template <int NX, int NU>
using SparseLdlIpmSolver = IpmQpSolver<NX, NU, SparseLdlKkt<NX, NU>>;

extern template class IpmQpSolver<6, 2, SparseLdlKkt<6, 2>>;
extern template class IpmQpSolver<6, 1, SparseLdlKkt<6, 1>>;
extern template class IpmQpSolver<3, 1, SparseLdlKkt<3, 1>>;
extern template class IpmQpSolver<9, 2, SparseLdlKkt<9, 2>>;

}  // namespace hitch::ocp
