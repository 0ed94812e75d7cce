// The one instantiation of the OCP solver and the controller for TractorProblem.
#include "components/nmpc/nmpc_controller_impl.hpp"

template class hitch::ocp::OcpSolver<hitch::nmpc::TractorProblem>;
template class hitch::nmpc::NmpcController<hitch::nmpc::TractorProblem>;
