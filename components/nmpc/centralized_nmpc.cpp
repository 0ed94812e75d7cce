// The one instantiation of the OCP solver and the controller for CentralizedProblem.
#include "components/nmpc/nmpc_controller_impl.hpp"

template class hitch::ocp::OcpSolver<hitch::nmpc::CentralizedProblem>;
template class hitch::nmpc::NmpcController<hitch::nmpc::CentralizedProblem>;
