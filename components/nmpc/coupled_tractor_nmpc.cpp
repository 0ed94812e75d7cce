// The one instantiation of the OCP solver and the controller for CoupledTractorProblem.
#include "components/nmpc/coupled_tractor_problem.hpp"
#include "components/nmpc/nmpc_controller_impl.hpp"

template class hitch::ocp::OcpSolver<hitch::nmpc::CoupledTractorProblem>;
template class hitch::nmpc::NmpcController<hitch::nmpc::CoupledTractorProblem>;
