#pragma once
// hitch's fast QP backend: the interior point method of ipm_core.hpp with its Newton systems
// solved by a backward Riccati recursion over the stages on fixed-size Eigen blocks (the
// structure HPIPM exploits), O(N (nx + nu)^3) per iteration. Calls: ipm_qp_solver.hpp.
#include "components/ocp/ipm_qp_solver.hpp"
#include "components/ocp/riccati_ipm_recursion.hpp"

namespace hitch::ocp {

template <int NX, int NU>
using RiccatiIpmSolver = IpmQpSolver<NX, NU, RiccatiRecursion<NX, NU>>;

extern template class IpmQpSolver<6, 2, RiccatiRecursion<6, 2>>;
extern template class IpmQpSolver<6, 1, RiccatiRecursion<6, 1>>;
extern template class IpmQpSolver<3, 1, RiccatiRecursion<3, 1>>;
extern template class IpmQpSolver<9, 2, RiccatiRecursion<9, 2>>;

}  // namespace hitch::ocp
