"""Centre-of-mass plan from a ZMP reference: cart-table model (linear inverted pendulum) with LQ
preview control, after Kajita et al. (2003).

State per horizontal axis x = (c, ċ, c̈), input the CoM jerk, output the ZMP p = c - (z_c/g) c̈.
The controller minimises Σ Q (p - p_ref)² + R u² over an infinite horizon with the reference known
``preview`` seconds ahead: u_k = -K x_k + Σ_j F_j p_ref[k+1+j] (standard LQ tracking; F_j from the
discrete Riccati solution). Both axes share the gains.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_discrete_are
from scipy.signal import fftconvolve

GRAVITY = 9.81


@dataclass(frozen=True)
class PreviewGains:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    K: np.ndarray  # (3,)
    F: np.ndarray  # (N,) preview gains for p_ref[k+1 .. k+N]


def preview_gains(
    dt: float, com_height: float, preview: float = 2.0, q: float = 1.0, r: float = 1e-7
) -> PreviewGains:
    """Discrete cart-table model and LQ preview gains for sampling time ``dt`` (s)."""
    A = np.array([[1.0, dt, 0.5 * dt**2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([[dt**3 / 6.0], [0.5 * dt**2], [dt]])
    C = np.array([[1.0, 0.0, -com_height / GRAVITY]])
    Q = q * C.T @ C
    P = solve_discrete_are(A, B, Q, np.array([[r]]))
    denom = (r + B.T @ P @ B).item()
    K = (B.T @ P @ A / denom).ravel()
    Ac = A - B @ K[None, :]
    n = max(1, int(round(preview / dt)))
    F = np.empty(n)
    g = q * C.T  # (Ac^T)^j C^T Q
    for j in range(n):
        F[j] = (B.T @ g).item() / denom
        g = Ac.T @ g
    return PreviewGains(A, B, C.ravel(), K, F)


def preview_com(zmp_ref: np.ndarray, gains: PreviewGains) -> tuple[np.ndarray, np.ndarray]:
    """CoM states (T, 3, D) (position, velocity, acceleration per axis) tracking zmp_ref (T, D), and
    the model's ZMP (T, D). Starts at rest on zmp_ref[0]; the reference is held after its end."""
    ref = np.asarray(zmp_ref, dtype=np.float64)
    n_t, n = len(ref), len(gains.F)
    padded = np.concatenate([ref, np.repeat(ref[-1:], n + 1, axis=0)])
    # Σ_j F_j ref[k+1+j] for every k at once: a correlation with the gains.
    ahead = np.stack(
        [fftconvolve(padded[1:, d], gains.F[::-1], mode="valid")[:n_t] for d in range(ref.shape[1])], axis=1
    )
    x = np.zeros((3, ref.shape[1]))
    x[0] = ref[0]
    states = np.empty((n_t, 3, ref.shape[1]))
    for k in range(n_t):
        states[k] = x
        u = ahead[k] - gains.K @ x
        x = gains.A @ x + gains.B @ u[None, :]
    zmp = np.einsum("j,tjd->td", gains.C, states)
    return states, zmp
