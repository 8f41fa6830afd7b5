#!/usr/bin/env python3
"""Independent reference values for the drag closures of theory/.

Each closure is evaluated here in its PUBLISHED form (a force per particle, a two-fluid
exchange coefficient beta, or a fixed-bed pressure drop), in plain Python, without the
dimensionless rewriting used in the C++ headers, and converted to the drag force alone on one
particle (spec README item 3) by the conversion each header states. The rows are written to
closures.csv beside this script, read by theory/tests/test_closures.cpp; regenerate with
    /usr/bin/python3 theory/tests/reference/closures_reference.py > theory/tests/reference/closures.csv
"""
import math

g = 9.81
MATERIALS = {
    "water-glass": dict(d=200e-6, rho_p=2500.0, rho_f=1000.0, mu=1.3e-3),
    "alumina-air": dict(d=70e-6, rho_p=1000.0, rho_f=1.205, mu=1.8e-5),
}


def cd_dallavalle(Re):
    return (0.63 + 4.8 / math.sqrt(Re)) ** 2


def cd_schiller_naumann(Re):
    return 24.0 / Re * (1 + 0.15 * Re ** 0.687) if Re < 1000 else 0.44


def difelice(m, eps, w):  # Eq. (2)-(3) of the paper, w = |u - v| interstitial
    R = m["d"] / 2
    Re = m["rho_f"] * m["d"] * eps * w / m["mu"]
    chi = 3.7 - 0.65 * math.exp(-((1.5 - math.log10(Re)) ** 2) / 2)
    return 0.5 * cd_dallavalle(Re) * m["rho_f"] * math.pi * R**2 * eps**2 * w * w * eps ** (-chi)


def rong(m, eps, w):  # Rong, Dong, Yu (2013): Di Felice's f0 with their exponent
    R = m["d"] / 2
    Re = m["rho_f"] * m["d"] * eps * w / m["mu"]
    beta = 2.65 * (eps + 1) - (5.3 - 3.5 * eps) * eps**2 * math.exp(-((1.5 - math.log10(Re)) ** 2) / 2)
    return 0.5 * cd_dallavalle(Re) * m["rho_f"] * math.pi * R**2 * eps**2 * w * w * eps ** (-beta)


def vp(m):
    return math.pi * m["d"] ** 3 / 6


def wen_yu(m, eps, w):  # two-fluid beta; f_d = beta w V_p / (1 - eps)
    Re = m["rho_f"] * m["d"] * eps * w / m["mu"]
    beta = 0.75 * cd_schiller_naumann(Re) * m["rho_f"] * eps * (1 - eps) * w / m["d"] * eps ** (-2.65)
    return beta * w * vp(m) / (1 - eps)


def ergun(m, eps, w):  # fixed-bed pressure drop; fluid balance eps dp/L = n f_d
    U = eps * w
    dpdL = 150 * m["mu"] * (1 - eps) ** 2 * U / (eps**3 * m["d"] ** 2) + 1.75 * m["rho_f"] * (1 - eps) * U**2 / (eps**3 * m["d"])
    n = (1 - eps) / vp(m)
    return eps * dpdL / n


def gidaspow(m, eps, w):
    return ergun(m, eps, w) if eps < 0.8 else wen_yu(m, eps, w)


def beetstra(m, eps, w):  # Beetstra et al. (2007) Eq. (14), F normalised by 3 pi mu d U_s
    phi = 1 - eps
    U = eps * w
    Re = m["rho_f"] * m["d"] * U / m["mu"]
    F = (10 * phi / (1 - phi) ** 2 + (1 - phi) ** 2 * (1 + 1.5 * math.sqrt(phi))
         + 0.413 * Re / (24 * (1 - phi) ** 2)
         * (1 / (1 - phi) + 3 * phi * (1 - phi) + 8.4 * Re ** -0.343)
         / (1 + 10 ** (3 * phi) * Re ** (-(1 + 4 * phi) / 2)))
    return 3 * math.pi * m["mu"] * m["d"] * U * F


def richardson_zaki(m, eps, w):  # f_d = eps f_single(U_s eps^-n), Dallavalle single drag
    Ar = m["rho_f"] * (m["rho_p"] - m["rho_f"]) * g * m["d"] ** 3 / m["mu"] ** 2
    A = 0.043 * Ar**0.57
    n = (4.8 + 2.4 * A) / (1 + A)  # Khan-Richardson: (4.8 - n)/(n - 2.4) = 0.043 Ar^0.57
    U1 = eps * w * eps ** (-n)
    Re1 = m["rho_f"] * m["d"] * U1 / m["mu"]
    return eps * 0.5 * cd_dallavalle(Re1) * m["rho_f"] * math.pi * (m["d"] / 2) ** 2 * U1**2


CLOSURES = {"difelice": difelice, "richardson-zaki": richardson_zaki, "wen-yu": wen_yu,
            "ergun": ergun, "gidaspow": gidaspow, "beetstra": beetstra, "rong": rong}

if __name__ == "__main__":
    print("# source: theory/tests/reference/closures_reference.py (published forms, evaluated independently)")
    print("closure,material,eps,U_s,f_d")
    for name, f in CLOSURES.items():
        for mat, m in MATERIALS.items():
            for eps in (0.45, 0.6, 0.85, 0.98):
                for Re_target in (0.05, 2.0, 40.0):
                    U = Re_target * m["mu"] / (m["rho_f"] * m["d"])
                    w = U / eps
                    print(f"{name},{mat},{eps:.2f},{U:.17g},{f(m, eps, w):.17g}")
