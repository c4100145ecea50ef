#!/usr/bin/python3
"""postprocess/scene.py, where the ParaView views look:
  - the benchmark's scene is the fixed one (+z and +y cameras, slice z = 0,
    caps cut at y = 0);
  - a segmented vessel's scene on a synthetic bifurcation with a dome (a
    planar Y of tubes in the plane z = 0, tilted by a known rotation, and
    a ball on its crotch): the slice plane's normal is the Y's plane normal,
    the front camera looks along it with the dome up, the dome camera looks
    from the dome, both cameras orthonormal, no caps cut;
  - the labels' orientation: VTK's own matrix from the angles (vtkActor)
    turns the text's x, y, z to the screen's right, up and the camera
    direction, for the fixed cameras and random ones.

Usage: test_scene.py
"""
import os
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "postprocess"))
import scene  # noqa: E402


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def tube(start, end, radius, n=400, rng=None):
    """Points on a tube's surface from start to end."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    axis = (end - start) / np.linalg.norm(end - start)
    a = np.cross(axis, [0, 0, 1.0])
    a = a / np.linalg.norm(a)
    b = np.cross(axis, a)
    s, phi = rng.random(n), 2 * np.pi * rng.random(n)
    return start + np.outer(s, end - start) + radius * (np.outer(np.cos(phi), a)
                                                        + np.outer(np.sin(phi), b))


class VesselScene(unittest.TestCase):
    def setUp(self):
        rng = np.random.default_rng(7)
        mm = 1e-3
        # a Y in the plane z = 0: parent along -y, daughters at +-40 deg, the
        # dome ball on the crotch beyond the bifurcation point (0, 0, 0)
        parts = [tube((0, -20, 0), (0, 0, 0), 1.7, rng=rng),
                 tube((0, 0, 0), (12, 14, 0), 1.5, rng=rng),
                 tube((0, 0, 0), (-12, 14, 0), 1.5, rng=rng)]
        phi, theta = 2 * np.pi * rng.random(300), np.arccos(2 * rng.random(300) - 1)
        dome_centre = np.array([0.0, 4.0, 0.0])
        parts.append(dome_centre + 3.0 * np.column_stack(
            [np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)]))
        self.turn = rotation([1.0, 2.0, 0.5], 0.7)
        self.shift = np.array([50.0, 40.0, 30.0])
        self.x = (np.concatenate(parts) @ self.turn.T + self.shift) * mm
        self.centre = (dome_centre @ self.turn.T + self.shift) * mm
        self.s = scene.vessel_scene(self.x, self.centre)

    def test_slice_is_the_vessel_plane_through_the_ball(self):
        normal = self.turn @ [0, 0, 1.0]
        n = np.array(self.s.slice_normal)
        print(f"slice normal {n}, the Y's plane normal {normal}: "
              f"|cos| = {abs(n @ normal):.6f}")
        self.assertGreater(abs(n @ normal), 0.999)
        np.testing.assert_allclose(self.s.slice_origin, self.centre)
        self.assertIsNone(self.s.caps)

    def test_cameras(self):
        n = np.array(self.s.slice_normal)
        for d, up in (self.s.front, self.s.dome):
            self.assertAlmostEqual(np.linalg.norm(d), 1.0, places=12)
            self.assertAlmostEqual(np.linalg.norm(up), 1.0, places=12)
            self.assertAlmostEqual(np.dot(d, up), 0.0, places=12)
        np.testing.assert_allclose(self.s.front[0], n)
        # the dome up in the front view, seen from the dome in the other: the
        # direction from the wall's centroid to the ball's centre, in the plane
        towards = self.centre - self.x.mean(axis=0)
        towards = towards - (towards @ n) * n
        towards /= np.linalg.norm(towards)
        np.testing.assert_allclose(self.s.front[1], towards, atol=1e-12)
        np.testing.assert_allclose(self.s.dome[0], towards, atol=1e-12)
        # here the parent's axis (the Y's symmetry line) points to the dome
        self.assertGreater(np.dot(towards, self.turn @ [0, 1.0, 0]), 0.95)


class Benchmark(unittest.TestCase):
    def test_fixed_scene(self):
        s = scene.benchmark_scene()
        self.assertEqual(s.front, scene.FRONT)
        self.assertEqual(s.dome, scene.DOME)
        self.assertEqual(s.slice_normal, (0.0, 0.0, 1.0))
        self.assertEqual(s.caps[1], (0, 1, 0))


class LabelOrientation(unittest.TestCase):
    def test_vtk_turns_the_text_to_face_the_camera(self):
        try:
            from vtkmodules.vtkRenderingCore import vtkActor
        except ImportError:
            self.skipTest("no VTK (Debian python3-paraview)")
        rng = np.random.default_rng(3)
        cameras = [scene.FRONT, scene.DOME]
        for _ in range(20):
            d = rng.normal(size=3)
            d /= np.linalg.norm(d)
            up = rng.normal(size=3)
            up -= (up @ d) * d
            cameras.append((d, up / np.linalg.norm(up)))
        worst = 0.0
        for d, up in cameras:
            actor = vtkActor()
            actor.SetOrientation(*scene.text_orientation((d, up)))
            m = actor.GetMatrix()
            got = np.array([[m.GetElement(i, j) for j in range(3)] for i in range(3)])
            want = np.column_stack([np.cross(up, d), up, d])
            worst = max(worst, np.abs(got - want).max())
        print(f"{len(cameras)} cameras: VTK's matrix from the angles within {worst:.1e}")
        self.assertLess(worst, 1e-12)


if __name__ == "__main__":
    unittest.main(verbosity=2)
