"""run.instance from the scripts' side: the values stickies-config resolves
($STICKIES_BIN, configs/sim.yaml), and the old --port flags."""
import os
import unittest

from stickies_scripts import instance

SIM = os.path.join(os.environ.get("STICKIES_SOURCE_DIR", "."), "configs", "sim.yaml")


class InstanceTest(unittest.TestCase):
    def test_instance_zero_is_the_config(self):
        i = instance.resolve(os.environ["STICKIES_BIN"], SIM, 0)
        self.assertEqual((i.port, i.bulk_port), (7667, 7668))
        self.assertEqual((i.ring, i.camera_ring), ("/stickies_frames", "/stickies_sim_camera"))
        self.assertEqual(i.set, "run.instance=0")

    def test_derived_and_explicit(self):
        i = instance.resolve(os.environ["STICKIES_BIN"], SIM, 22)
        self.assertEqual(i.url, "udpm://239.255.76.67:7711?ttl=0&recv_buf_size=4194304")
        self.assertEqual(i.bulk_port, 7712)
        self.assertEqual(i.shm_paths(), ["/dev/shm/stickies_frames_i22", "/dev/shm/stickies_sim_camera_i22"])
        j = instance.resolve(os.environ["STICKIES_BIN"], SIM, 22, ["transport.ring=/mine"])
        self.assertEqual((j.ring, j.port), ("/mine", 7711))

    def test_bad_config_exits_with_the_message(self):
        with self.assertRaises(SystemExit) as e:
            instance.resolve(os.environ["STICKIES_BIN"], SIM, -1)
        self.assertIn("run.instance: must be in [0, 20000]", str(e.exception))

    def test_old_port_flags(self):
        self.assertEqual(instance.from_port(7711), 22)
        self.assertEqual(instance.from_port(7860), 97)  # even: the instance of the next port (7861)
        self.assertEqual(instance.url_port("udpm://239.255.76.67:8001?ttl=0"), 8001)
        with self.assertRaises(SystemExit):
            instance.from_port(7000)


if __name__ == "__main__":
    unittest.main()
