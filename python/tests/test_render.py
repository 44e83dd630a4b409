"""env.render() and obs="rgb": H x W x 3 uint8 from the OSMesa renderer, deterministic, showing the
state (the scene differs from the background, a moved arm changes the image)."""
import unittest

import numpy as np

import playground

BACKGROUND = np.array([200, 203, 208], dtype=np.uint8)  # render/renderer.h kBackground


class RenderTest(unittest.TestCase):
    def test_render(self):
        env = playground.make(size=64)
        obs, _ = env.reset(seed=0)
        img = env.render()
        self.assertEqual(img.shape, (64, 64, 3))
        self.assertEqual(img.dtype, np.uint8)
        self.assertGreater(np.mean(np.any(img != BACKGROUND, axis=2)), 0.2)
        self.assertEqual(env.render().tobytes(), img.tobytes())
        other = playground.make(size=64)
        other.reset(seed=0)
        self.assertEqual(other.render().tobytes(), img.tobytes())
        target = obs[:8].copy()
        target[0] += 0.2
        for _ in range(20):
            env.step(target)
        self.assertNotEqual(env.render().tobytes(), img.tobytes())
        self.assertIsNone(playground.make(render_mode=None).render())

    def test_rgb_observations(self):
        env = playground.make("push_blue", obs="rgb", size=32)
        self.assertEqual(env.observation_space.shape, (32, 32, 3))
        self.assertEqual(env.observation_space.dtype, np.uint8)
        obs, info = env.reset(seed=1)
        self.assertEqual(obs.shape, (32, 32, 3))
        self.assertTrue(env.observation_space.contains(obs))
        self.assertEqual(info["state"].shape, (22,))
        self.assertEqual(obs.tobytes(), env.render().tobytes())
        obs, _, _, _, info = env.step(info["state"][:8])
        self.assertEqual(obs.dtype, np.uint8)
        self.assertIn("state", info)

    def test_bad_size(self):
        with self.assertRaisesRegex(ValueError, "size"):
            playground.make(size=0)


if __name__ == "__main__":
    unittest.main()
