// The one instantiation of the OCP solver and the controller for CooperativeTractorProblem.
#include "components/nmpc/nmpc_controller_impl.hpp"

template class hitch::ocp::OcpSolver<hitch::nmpc::CooperativeTractorProblem>;
template class hitch::nmpc::NmpcController<hitch::nmpc::CooperativeTractorProblem>;
