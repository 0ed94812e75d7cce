// The one instantiation of the OCP solver and the controller for TrailerProblem.
#include "components/nmpc/nmpc_controller_impl.hpp"

template class hitch::ocp::OcpSolver<hitch::nmpc::TrailerProblem>;
template class hitch::nmpc::NmpcController<hitch::nmpc::TrailerProblem>;
