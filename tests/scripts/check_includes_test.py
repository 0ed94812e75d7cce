#!/usr/bin/python3
"""scripts/check-includes.py on small trees: it refuses a forbidden include and a forbidden
link, each at its file and line, and passes what the rules allow, and the repository itself."""
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "check-includes.py"


def run(root):
    return subprocess.run([sys.executable, str(SCRIPT), str(root)], capture_output=True, text=True)


class CheckIncludesTest(unittest.TestCase):
    def tree(self, files):
        directory = tempfile.TemporaryDirectory()
        self.addCleanup(directory.cleanup)
        root = pathlib.Path(directory.name)
        for path, text in files.items():
            (root / path).parent.mkdir(parents=True, exist_ok=True)
            (root / path).write_text(text)
        return root

    MODEL = {"components/model/CMakeLists.txt": "hitch_add_library(hitch_model HEADER_ONLY DEPS Eigen3::Eigen)\n",
             "components/model/model.hpp": "#pragma once\n"}

    def test_the_repository_follows_its_rules(self):
        result = run(ROOT)
        self.assertEqual(result.returncode, 0, result.stderr)

    def test_a_hil_file_including_a_component_is_refused_at_its_line(self):
        root = self.tree({**self.MODEL, "hil/plant/plant.cpp": '#include <cmath>\n#include "components/model/model.hpp"\n'})
        result = run(root)
        self.assertEqual(result.returncode, 1)
        self.assertIn('hil/plant/plant.cpp:2: includes "components/model/model.hpp": hil/ may include only', result.stderr)

    def test_a_hil_library_linking_a_component_is_refused_at_its_line(self):
        root = self.tree({**self.MODEL,
                          "hil/plant/CMakeLists.txt": "# the plant\nhitch_add_library(hitch_hil_plant\n"
                                                      "  SOURCES plant.cpp\n  DEPS hitch_model yaml-cpp)\n",
                          "hil/plant/plant.cpp": "int plant = 0;\n"})
        result = run(root)
        self.assertEqual(result.returncode, 1)
        self.assertIn("hil/plant/CMakeLists.txt:2: hitch_hil_plant links hitch_model (components/model/): "
                      "hil/ may include only", result.stderr)

    def test_target_link_libraries_is_checked_too(self):
        root = self.tree({**self.MODEL,
                          "supervisor/CMakeLists.txt": "add_library(hitch_supervisor STATIC supervisor.cpp)\n"
                                                       "target_link_libraries(hitch_supervisor PUBLIC hitch_model)\n",
                          "supervisor/supervisor.cpp": "int supervisor = 0;\n"})
        result = run(root)
        self.assertEqual(result.returncode, 1)
        self.assertIn("supervisor/CMakeLists.txt:2: hitch_supervisor links hitch_model", result.stderr)

    def test_a_hil_test_may_link_a_component_and_the_test_support(self):
        root = self.tree({**self.MODEL,
                          "tests/CMakeLists.txt": "add_library(hitch_test_support STATIC support/counter.cpp)\n",
                          "tests/support/counter.cpp": "int counter = 0;\n",
                          "hil/plant/CMakeLists.txt": "hitch_add_library(hitch_hil_plant SOURCES plant.cpp DEPS yaml-cpp)\n"
                                                      "hitch_add_test(plant_test SOURCES test/plant_test.cpp\n"
                                                      "  DEPS hitch_hil_plant hitch_model hitch_test_support)\n",
                          "hil/plant/plant.cpp": "int plant = 0;\n",
                          "hil/plant/test/plant_test.cpp": '#include "components/model/model.hpp"\n'})
        result = run(root)
        self.assertEqual(result.returncode, 0, result.stderr)


if __name__ == "__main__":
    unittest.main()
