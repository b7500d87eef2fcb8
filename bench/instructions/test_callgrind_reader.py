#!/usr/bin/python3
"""The callgrind output reader of run_instruction_budget.py on a hand-written file: call
counts and inclusive costs summed over call sites, compressed names resolved."""

import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_instruction_budget as rib  # noqa: E402

SAMPLE = """# callgrind format
version: 1
creator: callgrind-3.19.0
positions: line
events: Ir
summary: 1000

ob=(1) /bin/footingd
fl=(1) a.cpp
fn=(1) main
1 10
cfl=(1)
cfn=(2) footing::segmentation::FelzenszwalbSegmenter::segment(footing::ImageRgb8 const&)
calls=2 5
+2 600
cfn=(3) footing::onboard_core::TerrainPipeline::on_scan(footing::LaserScan const&)
calls=3 7
3 90

fn=(4) loop
cfn=(3)
calls=1 7
4 30
cfn=(2)
calls=1 5
* 200
"""


class ReaderTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = Path(self.dir.name) / "cg.out"
        self.path.write_text(SAMPLE, encoding="utf-8")

    def tearDown(self):
        self.dir.cleanup()

    def test_sums_calls_and_inclusive_cost_over_call_sites(self):
        totals = rib.parse_callgrind(self.path)
        calls, ir, names = rib.find(totals, r"^footing::segmentation::FelzenszwalbSegmenter::segment\(")
        self.assertEqual((calls, ir), (3, 800))
        self.assertEqual(len(names), 1)
        calls, ir, _ = rib.find(totals, r"TerrainPipeline::on_scan\(")
        self.assertEqual((calls, ir), (4, 120))

    def test_unknown_function_has_no_calls(self):
        totals = rib.parse_callgrind(self.path)
        self.assertEqual(rib.find(totals, r"^nothing\(")[:2], (0, 0))

    def test_refuses_a_file_without_ir(self):
        self.path.write_text("events: Dr\n", encoding="utf-8")
        with self.assertRaises(rib.BudgetError):
            rib.parse_callgrind(self.path)


if __name__ == "__main__":
    unittest.main()
