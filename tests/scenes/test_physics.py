"""Scenes declare the physics parts they use; solvers refuse parts they do not implement."""
import itertools

import numpy as np
import pytest

from sphverify.errors import InputError
from sphverify.scenes import PARTICLE_SOLVER, SCENES, CouetteScene, Physics, PoiseuilleScene, Scene, SolverParts
from sphverify import simulate


def test_couette_and_poiseuille_declare_their_parts_from_their_parameters():
    for sc in (CouetteScene(), CouetteScene(Uw=-0.5), CouetteScene(Uw=0.0), PoiseuilleScene(), PoiseuilleScene(G=3.0)):
        ph = sc.physics
        assert ph.body_force == (sc.G != 0.0)
        assert ph.moving_walls == (sc.U_bottom != 0.0 or sc.U_top != 0.0)
        assert ph.particles_move == (sc.G != 0.0 or sc.U_top != 0.0)
        assert ph.walls == ("bottom", "top") and ph.viscosity and ph.x_periodic
        assert not (ph.pressure or ph.continuity or ph.vertical_motion)
        ph.check_supported()                                        # the particle solver runs them
    assert SCENES.resolve("couette").physics.parts == {"viscosity", "moving_walls", "particles_move",
                                                       "x_periodic", "bottom_wall", "top_wall"}
    assert "body_force" in SCENES.resolve("poiseuille").physics.parts


@pytest.mark.parametrize("scene,wall", [(CouetteScene(), "ffp"), (CouetteScene(Uw=0.0), "gp-asm"),
                                        (PoiseuilleScene(), "gp-u0m")])
def test_declared_particle_motion_matches_a_run_from_rest(scene, wall):
    """particles_move is what a run shows: from rest, the velocity leaves zero iff it is declared."""
    r = simulate(scene, wall, "mvt", h=0.1, start="rest", t_end=0.2, solver="particles")
    assert (np.abs(r.u).max() > 0.0) == scene.physics.particles_move


@pytest.mark.parametrize("flags", list(itertools.product([False, True], repeat=4)))
def test_row_reducible_needs_no_vertical_motion_pressure_or_continuity_and_x_periodic(flags):
    vertical, pressure, continuity, periodic = flags
    ph = Physics(vertical_motion=vertical, pressure=pressure, continuity=continuity, x_periodic=periodic)
    assert ph.row_reducible == (periodic and not any((vertical, pressure, continuity)))


@pytest.mark.parametrize("part", ["pressure", "continuity", "vertical_motion"])
def test_particle_solver_refuses_parts_it_does_not_implement(part):
    ph = Physics(**{part: True})
    with pytest.raises(InputError, match=part):
        ph.check_supported()
    # a solver that implements the part accepts the scene, and scenes without it are untouched
    later = SolverParts("later solver", PARTICLE_SOLVER.implements | {part}, PARTICLE_SOLVER.requires)
    ph.check_supported(later)
    CouetteScene().physics.check_supported(later)


@pytest.mark.parametrize("kw,name", [(dict(x_periodic=False), "x_periodic"), (dict(walls=("bottom",)), "top_wall"),
                                     (dict(viscosity=False), "viscosity")])
def test_particle_solver_refuses_a_scene_without_a_part_it_requires(kw, name):
    with pytest.raises(InputError, match=name):
        Physics(**kw).check_supported()


def test_simulate_refuses_a_scene_with_pressure():
    class Pressurised(CouetteScene):
        id = "pressurised"

        @property
        def physics(self):
            return Physics(moving_walls=True, pressure=True)

    with pytest.raises(InputError, match="pressure"):
        simulate(Pressurised(), "gp-asm", "mvt", h=0.1, t_end=0.04, solver="particles")


def test_walls_are_normalised_and_validated():
    assert Physics(walls=["top", "bottom"]).walls == ("bottom", "top")
    assert Physics(walls="top").walls == ("top",)
    for bad in (("side",), ("top", "top")):
        with pytest.raises(InputError, match="walls"):
            Physics(walls=bad)
    with pytest.raises(InputError, match="pressure"):
        Physics(pressure=1)


def test_physics_is_frozen():
    with pytest.raises(AttributeError):
        Physics().pressure = True


def test_base_scene_derives_its_physics():
    class Plain(Scene):
        id = "plain"
        G, U_top = 0.0, 0.0

    ph = Plain().physics
    assert not (ph.body_force or ph.moving_walls or ph.particles_move)
