"""The shear modulus of a perfect lattice under Clavet's pair force at rest.

docs/MODEL.md section 4, "The perfect lattice's shear modulus". At rest the
pressures are uniform with P = -kappa P_near, so the relaxation's pair force
is F(r) ~ (1 - q)^2 - kappa (1 - q) (repulsive positive), the force of the
potential phi(q) = h ((1 - q)^3 / 3 - kappa (1 - q)^2 / 2). The shear modulus
is G = (1 / A) d^2 E / d gamma^2 for a simple shear x -> x + gamma y, here by
central differences, per particle of area spacing^2 = 1, in units of P_near h.

    /usr/bin/python3 scripts/lattice_shear_modulus.py

prints, for the triangular and the square lattice, h / spacing, the lattice's
kernel sums sum (1 - q)^2 and sum (1 - q)^3, and G at four orientations of
the lattice for kappa = 0.5 and 0.56.
"""
import numpy as np

SHELLS = 24  # lattice points out to this many spacings: well past h


def lattice(kind):
    """The lattice points of unit number density, without the origin."""
    if kind == "triangular":
        a = np.sqrt(2 / np.sqrt(3))  # side of a triangle whose cell has area 1
        i, j = np.meshgrid(np.arange(-SHELLS, SHELLS + 1), np.arange(-SHELLS, SHELLS + 1))
        points = np.stack([a * (i + 0.5 * j).ravel(), a * np.sqrt(3) / 2 * j.ravel()], 1)
    else:
        i, j = np.meshgrid(np.arange(-SHELLS, SHELLS + 1), np.arange(-SHELLS, SHELLS + 1))
        points = np.stack([i.ravel(), j.ravel()], 1).astype(float)
    return points[np.hypot(points[:, 0], points[:, 1]) > 1e-9]


def energy(points, ratio, kappa, shear, angle):
    """Half the pair potential summed over one particle's neighbours, the
    lattice turned by angle and then sheared."""
    c, s = np.cos(angle), np.sin(angle)
    turned = points @ np.array([[c, -s], [s, c]]).T
    x = turned[:, 0] + shear * turned[:, 1]
    q = np.hypot(x, turned[:, 1]) / ratio
    u = 1 - q[q < 1]
    return 0.5 * ratio * (u**3 / 3 - kappa * u**2 / 2).sum()


def shear_modulus(points, ratio, kappa, angle, step=1e-3):
    e0 = energy(points, ratio, kappa, 0.0, angle)
    e_plus = energy(points, ratio, kappa, step, angle)
    e_minus = energy(points, ratio, kappa, -step, angle)
    return (e_plus + e_minus - 2 * e0) / step**2


def main():
    angles = (0, np.pi / 12, np.pi / 6, np.pi / 4)
    for kind in ("triangular", "square"):
        points = lattice(kind)
        print(kind)
        for ratio in np.arange(2.5, 5.01, 0.1):
            q = np.hypot(points[:, 0], points[:, 1]) / ratio
            u = 1 - q[q < 1]
            columns = [
                " ".join(f"{shear_modulus(points, ratio, kappa, a):+.4f}" for a in angles)
                for kappa in (0.5, 0.56)
            ]
            print(f"h/s {ratio:.1f}  sum(1-q)^2 {(u**2).sum():6.2f}  sum(1-q)^3 {(u**3).sum():6.2f}"
                  f"  G: {' | '.join(columns)}")


if __name__ == "__main__":
    main()
