"""ermcsi.simulate: the arrays are the CLI's numbers, the metrics agree with the trajectory."""
import csv
import os
import subprocess
import tempfile
import unittest

import numpy as np

import ermcsi

SOURCE_DIR = os.environ.get("ERMCSI_SOURCE_DIR", "")
TOOLS_DIR = os.environ.get("ERMCSI_TOOLS_DIR", "")


class SimulateTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.traj, cls.metrics = ermcsi.simulate(controller="type1", duration=0.2)

    def test_arrays_and_units(self):
        t, theta = self.traj["t"], self.traj["theta"]
        n = t.shape[0]
        self.assertEqual(n, 201)  # 1 ms grid, both ends
        np.testing.assert_allclose(np.diff(t), 1e-3, rtol=1e-9)
        for name in ("r", "theta_bar", "theta", "dtheta", "u_cmd", "u"):
            self.assertEqual(self.traj[name].shape, (n, 2), name)
            self.assertTrue(np.all(np.isfinite(self.traj[name])), name)
        rows, cols = self.traj["kf_shape"]
        self.assertEqual(self.traj["kf"].shape, (n, rows * cols))
        self.assertEqual(self.traj["units"]["theta"], "rad")
        self.assertEqual(self.traj["units"]["dtheta"], "rad/s")
        self.assertEqual(self.traj["units"]["u"], "N m")

    def test_metrics_agree_with_the_trajectory(self):
        err = np.abs(self.traj["theta_bar"] - self.traj["theta"])
        # max |θ̄ − θ| over the solver's steps is at least its maximum on the 1 ms grid
        for j in range(2):
            self.assertGreaterEqual(self.metrics["max_abs_error"][j] * (1 + 1e-12), err[:, j].max())
        # IAE on the solver's steps vs the trapezoid rule on the 1 ms grid: the error is smooth
        # on that scale, so they differ by the trapezoid error only (measured 4e-6 and 3e-3
        # relative for the two joints); 2e-2 leaves margin
        trapezoid = getattr(np, "trapezoid", None) or np.trapz  # numpy 2 renamed trapz
        iae_grid = trapezoid(err, self.traj["t"], axis=0)
        np.testing.assert_allclose(self.metrics["iae"], iae_grid, rtol=2e-2)
        self.assertIn("steps", self.metrics["solver"])

    @unittest.skipUnless(TOOLS_DIR, "ERMCSI_TOOLS_DIR not set")
    def test_same_numbers_as_the_cli_csv(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "run.csv")
            subprocess.run([os.path.join(TOOLS_DIR, "ermcsi-tune"), "simulate", "--controller",
                            "type1", "--duration", "0.2", "--csv", path], check=True,
                           stdout=subprocess.DEVNULL)
            with open(path, newline="") as f:
                rows = list(csv.reader(f))
        # The CSV header is "name [unit]"; compare by name.
        header, data = [c.split(" [")[0] for c in rows[0]], np.array(rows[1:], dtype=float)
        np.testing.assert_array_equal(data[:, header.index("t")], self.traj["t"])
        for j in range(2):
            # %.17g in the CSV round-trips doubles exactly
            np.testing.assert_array_equal(data[:, header.index(f"theta{j + 1}")],
                                          self.traj["theta"][:, j])
            np.testing.assert_array_equal(data[:, header.index(f"u{j + 1}")], self.traj["u"][:, j])

    @unittest.skipUnless(TOOLS_DIR, "ERMCSI_TOOLS_DIR not set")
    def test_config_file_as_the_cli_reads_it(self):
        toml = ('[scenario]\nbase = "paper-strict"\nduration = 0.1\n'
                '[controller]\nkind = "type1"\nalpha = 2e7\n')
        with tempfile.TemporaryDirectory() as tmp:
            config, path = os.path.join(tmp, "sim.toml"), os.path.join(tmp, "run.csv")
            with open(config, "w") as f:
                f.write(toml)
            traj, _ = ermcsi.simulate(config=config)
            subprocess.run([os.path.join(TOOLS_DIR, "ermcsi-tune"), "simulate", "--config", config,
                            "--csv", path], check=True, stdout=subprocess.DEVNULL)
            with open(path, newline="") as f:
                rows = list(csv.reader(f))
        data = np.array(rows[1:], dtype=float)
        self.assertEqual(traj["t"].shape[0], 101)
        names = [c.split(" [")[0] for c in rows[0]]
        np.testing.assert_array_equal(data[:, names.index("theta1")], traj["theta"][:, 0])
        # and the config really applied: α = 2e7 is not the default run
        default, _ = ermcsi.simulate(scenario="paper-strict", controller="type1", duration=0.1)
        self.assertFalse(np.array_equal(default["theta"], traj["theta"]))

    @unittest.skipUnless(SOURCE_DIR, "ERMCSI_SOURCE_DIR not set")
    def test_robot_from_urdf(self):
        urdf = os.path.join(SOURCE_DIR, "robots", "paper-two-link.urdf")
        traj, metrics = ermcsi.simulate(robot=urdf, duration=0.05)
        self.assertEqual(traj["theta"].shape, (51, 2))
        self.assertEqual(len(metrics["iae"]), 2)

    def test_mrac_from_config(self):
        # eq. (3): the [controller.mrac] table reaches the run; a wrong a-priori model (half the
        # inertia) tracks differently from the exact one.
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "m.toml")
            with open(path, "w") as f:
                f.write('[controller]\nkind = "mrac"\n[controller.mrac]\nmodel_scale = 0.5\n')
            half, metrics = ermcsi.simulate(config=path, duration=0.2)
        exact, _ = ermcsi.simulate(controller="mrac", duration=0.2)
        self.assertEqual(half["theta"].shape, (201, 2))
        self.assertTrue(np.all(np.isfinite(metrics["iae"])))
        self.assertFalse(np.array_equal(half["theta"], exact["theta"]))

    def test_invalid_names_raise_value_error(self):
        with self.assertRaisesRegex(ValueError, "controller"):
            ermcsi.simulate(controller="type9")
        with self.assertRaisesRegex(ValueError, "scenario"):
            ermcsi.simulate(scenario="paper-nope")
        with self.assertRaisesRegex(ValueError, "duration"):
            ermcsi.simulate(duration=-1.0)
        with self.assertRaisesRegex(ValueError, "seed"):
            ermcsi.simulate(seed=-1)
        with self.assertRaises(RuntimeError):
            ermcsi.simulate(robot="/nonexistent/arm.urdf")


if __name__ == "__main__":
    unittest.main()
