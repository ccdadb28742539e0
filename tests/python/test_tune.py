"""ermcsi.tune: a tiny budget on short windows gives named parameters and consistent costs."""
import math
import unittest

import ermcsi


class TuneTest(unittest.TestCase):
    def test_tiny_run(self):
        # 30 evaluations on 0.3 s windows: about 2 s
        r = ermcsi.tune(max_evals=30, window=0.3, pid_baseline=False, validation=False, threads=2)
        self.assertEqual(r["controller"], "type1")
        self.assertEqual(set(r["parameters"]), {"alpha", "beta", "d"})
        self.assertFalse(r["partial"])
        self.assertIsNone(r["pid"])
        self.assertTrue(math.isfinite(r["paper_cost"]))
        self.assertGreaterEqual(r["evaluations"], 1)
        self.assertLessEqual(r["evaluations"], 30)
        # type 1 is the reference controller: its paper parameters normalise J to 1 (tuning_problem.h)
        self.assertAlmostEqual(r["paper_cost"], 1.0, places=12)
        if r["found_feasible"]:
            # the paper's parameters are a candidate too, so the best cost is not worse
            self.assertLessEqual(r["tuned_cost"], r["paper_cost"] * (1 + 1e-9))
            self.assertGreater(r["parameters"]["d"], 0.5)

    def test_invalid_input(self):
        with self.assertRaisesRegex(ValueError, "max_evals|max-evals"):
            ermcsi.tune(max_evals=0)
        with self.assertRaisesRegex(ValueError, "controller"):
            ermcsi.tune(controller="nope")


if __name__ == "__main__":
    unittest.main()
