#pragma once
// What an IPOPT reference reports: IPOPT's verdict and the solution's trajectory.
#include <string>
#include <vector>

namespace hitch::ipopt_reference {

template <class State, class Input>
struct ShootingSolution {
  bool solved = false;   // IPOPT reported Solve_Succeeded
  std::string status;    // IPOPT's return status, for messages
  int iterations = 0;
  double cost = 0.0;     // the objective at the solution
  std::vector<State> x;  // k = 0..N
  std::vector<Input> u;  // k = 0..N-1
};

}  // namespace hitch::ipopt_reference
