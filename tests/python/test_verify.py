"""ermcsi.passivity_index and ermcsi.check_filter against closed forms."""
import math
import unittest

import ermcsi


class PassivityTest(unittest.TestCase):
    def test_first_order_lag(self):
        # 1/G(jω) = 1 + jω: Re = 1 at every ω
        self.assertAlmostEqual(ermcsi.passivity_index([1.0], [1.0, 1.0]), 1.0, places=14)

    def test_lead_lag_infimum_at_zero(self):
        # G = (s + 2)/(s + 1): Re[1/G(jω)] = (ω² + 2)/(ω² + 4), smallest (0.5) at ω = 0
        self.assertAlmostEqual(ermcsi.passivity_index([1.0, 2.0], [1.0, 1.0]), 0.5, places=14)

    def test_check_filter_verdicts(self):
        v = ermcsi.check_filter([1.0], [1.0, 1.0])
        self.assertTrue(v["osp"])
        self.assertTrue(v["stable"])
        self.assertEqual(v["negative_real_bands"], [])
        u = ermcsi.check_filter([1.0], [1.0, -1.0])
        self.assertFalse(u["stable"])
        self.assertFalse(u["osp"])
        self.assertAlmostEqual(u["poles"][0].real, 1.0, places=14)
        # G = 1/(s+1)³: Re G(jω) = (1 − 3ω²)/(1 + ω²)³ < 0 for ω > 1/√3
        c = ermcsi.check_filter([1.0], [1.0, 3.0, 3.0, 1.0])
        self.assertFalse(c["osp"])
        self.assertEqual(len(c["negative_real_bands"]), 1)
        low, high = c["negative_real_bands"][0]
        self.assertAlmostEqual(low, 1.0 / math.sqrt(3.0), places=9)
        self.assertEqual(high, math.inf)
        b = ermcsi.check_filter([1.0], [1.0, 3.0, 3.0, 1.0], band=(0.0, 0.5))
        self.assertTrue(b["band"]["osp"])

    def test_invalid_input(self):
        with self.assertRaisesRegex(ValueError, "num/den"):
            ermcsi.check_filter([1.0, 0.0, 0.0], [1.0, 1.0])  # improper
        with self.assertRaises(ValueError):
            ermcsi.passivity_index([1.0], [0.0])
        with self.assertRaises(ValueError):
            ermcsi.check_filter([1.0], [1.0, 1.0], band=(2.0, 1.0))


if __name__ == "__main__":
    unittest.main()
