"""APEX's decaying action prior (section 2.1): the weight w of the prior torque
w·kp(q_ref − q) over training, as a function of the *fraction* of training done.

The APEX authors' code runs 4096 worlds × 24 steps per iteration for 1000 iterations and decays
``w = γ^{t/k}`` (γ 0.99, k 100) over t, a per-world env-step counter (24 per iteration), so at the
end w = 0.99^{240} ≈ 0.09. We run far fewer worlds and other iteration counts, so every schedule
is defined on the fraction f = iteration / total_iterations of *our* run and reproduces the
paper's weight at the same fraction: exponential w(f) = γ^{f·1000·24/k}; cosine 1 for the first
``constant`` fraction, then ½(1 + cos π·progress) over the ``decay`` fraction, then 0; discrete
1 until f = 0.5, 0.5 until f = 1 (the code's 500 / 1000 of 1000 iterations), then 0.
Evaluation and deployment run with w = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

KINDS = ("exponential", "cosine", "discrete")


@dataclass(frozen=True)
class ActionPriorSchedule:
    """Prior weight over a run of ``total_iterations`` policy updates.

    kind: "exponential" | "cosine" | "discrete"; total_iterations: of this run; gamma, k: the
    exponential's base and scale (authors' code: 0.99, 100); paper_steps: per-world env steps of
    the paper's whole run (1000 iterations × 24); constant, decay: the cosine's fractions (our
    choice, the authors' values are not published: 0.2 and 0.6).
    """

    kind: str = "exponential"
    total_iterations: int = 1000
    gamma: float = 0.99
    k: float = 100.0
    paper_steps: int = 1000 * 24
    constant: float = 0.2
    decay: float = 0.6

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"ActionPriorSchedule.kind must be one of {KINDS}, got {self.kind!r}")
        if self.total_iterations < 1 or not 0.0 < self.gamma <= 1.0 or self.k <= 0:
            raise ValueError(
                f"ActionPriorSchedule needs total_iterations >= 1, 0 < gamma <= 1, k > 0: {self}"
            )
        if self.constant < 0 or self.decay <= 0:
            raise ValueError(f"ActionPriorSchedule needs constant >= 0 and decay > 0: {self}")

    def weight(self, iteration: int) -> float:
        """w at the start of ``iteration`` (0-based), in [0, 1]."""
        fraction = iteration / self.total_iterations
        if self.kind == "exponential":
            return self.gamma ** (fraction * self.paper_steps / self.k)
        if self.kind == "cosine":
            if fraction < self.constant:
                return 1.0
            progress = (fraction - self.constant) / self.decay
            return 0.5 * (1.0 + math.cos(math.pi * progress)) if progress < 1.0 else 0.0
        return 1.0 if fraction < 0.5 else (0.5 if fraction < 1.0 else 0.0)
