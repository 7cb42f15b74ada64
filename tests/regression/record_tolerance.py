"""How close a re-run must come to a record made on another machine.

The physics (MuJoCo's C library) replays bit for bit everywhere, but torch's CPU kernels pick
their instructions by the machine (AVX2 against AVX-512, and MKL's own dispatch), so a network's
float32 outputs differ in the last one or two bits from one CI machine to the next (seen: 6e-8 on
discriminator outputs near 0.5, 2e-7 on a summed return of 26). A record of network outputs is
therefore matched within a few float32 rounding steps: far below what any change of behaviour
moves (a changed option, seed or term moves these numbers by 1e-3 or more).
"""

import numpy as np

RELATIVE = 1e-6  # about eight float32 rounding steps
ABSOLUTE = 1e-9  # for values that are exactly zero in the record


def assert_matches_record(actual, expected, err_msg: str = "") -> None:
    """Raise unless ``actual`` equals the recorded ``expected`` up to float32 rounding."""
    np.testing.assert_allclose(actual, expected, rtol=RELATIVE, atol=ABSOLUTE, err_msg=err_msg)
