#!/usr/bin/python3
"""bench/solver_budgets.py's reading of a callgrind dump: a sample's Ir and the inclusive Ir of
the controllers' reset calls, whether callgrind first named the reset as a caller (fn=) or as a
callee (cfn=)."""
import importlib.util
import pathlib
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("solver_budgets", ROOT / "bench" / "solver_budgets.py")
solver_budgets = importlib.util.module_from_spec(spec)
spec.loader.exec_module(solver_budgets)

TRAILER_RESET = "hitch::nmpc::NmpcController<hitch::nmpc::TrailerProblem>::reset(Eigen::Matrix<double, 3, 1, 0, 3, 1> const&)"
CENTRAL_RESET = "hitch::nmpc::NmpcController<hitch::nmpc::CentralizedProblem>::reset(Eigen::Matrix<double, 6, 1, 0, 6, 1> const&)"

# One dump as callgrind writes it with compressed names: the trailer's reset is named where
# its own cost is listed (fn=) and called later by id alone; the centralized one is named at
# its call (cfn=) and called again by id.
DUMP = f"""version: 1
creator: callgrind-3.19.0
desc: Trigger: Client Request: sample 12
positions: line
events: Ir
summary: 9000
fn=(1) {TRAILER_RESET}
0 100
fn=(2) hitch::ControllerSet::reset()
0 50
cfn=(1)
calls=1 0
0 3000
cfn=(3) {CENTRAL_RESET}
calls=1 0
0 1500
cfn=(3)
calls=1 0
0 1200
cfn=(4) hitch::ocp::OcpSolver::prepare()
calls=1 0
0 2000
totals: 9000
"""


class ReadDumpTest(unittest.TestCase):
    def read(self, text):
        with tempfile.NamedTemporaryFile("w", suffix=".cg", delete=False) as f:
            f.write(text)
        self.addCleanup(pathlib.Path(f.name).unlink)
        return solver_budgets.read_dump(f.name)

    def test_the_sample_and_its_instructions(self):
        seq, ir, _ = self.read(DUMP)
        self.assertEqual(seq, 12)
        self.assertEqual(ir, 9000)

    def test_every_reset_call_counts_however_callgrind_first_named_it(self):
        _, _, resets = self.read(DUMP)
        self.assertEqual(dict(resets), {"TrailerProblem": 3000, "CentralizedProblem": 2700})

    def test_other_calls_are_not_resets(self):
        _, _, resets = self.read(DUMP.replace(TRAILER_RESET, "hitch::nmpc::NmpcController<hitch::nmpc::TrailerProblem>::prepare()"))
        self.assertEqual(dict(resets), {"CentralizedProblem": 2700})


if __name__ == "__main__":
    unittest.main()
