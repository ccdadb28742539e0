"""Every ```python block of the README runs as it is written."""
import os
import re
import unittest

SOURCE_DIR = os.environ.get("ERMCSI_SOURCE_DIR", "")


class ReadmeTest(unittest.TestCase):
    @unittest.skipUnless(SOURCE_DIR, "ERMCSI_SOURCE_DIR not set")
    def test_python_examples_run(self):
        with open(os.path.join(SOURCE_DIR, "README.md"), encoding="utf-8") as f:
            blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
        self.assertGreaterEqual(len(blocks), 1)
        for k, code in enumerate(blocks):
            with self.subTest(block=k):
                namespace = {}
                exec(compile(code, f"README.md python block {k}", "exec"), namespace)
                if "rho" in namespace:  # the value the README's comment promises
                    self.assertAlmostEqual(namespace["rho"], 0.5, places=14)


if __name__ == "__main__":
    unittest.main()
