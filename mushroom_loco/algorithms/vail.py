"""VAIL and VAILfO: GAIL(fO) with the variational discriminator bottleneck.

Peng et al., "Variational Discriminator Bottleneck: Improving Imitation Learning, Inverse RL,
and GANs by Constraining Information Flow", ICLR 2019; the fO variant encodes (s, s')
(the thesis, 3.5).
"""

from mushroom_loco.algorithms.gail import AdversarialImitation


class VAIL(AdversarialImitation):
    """Bottleneck discriminator on (s, a)."""

    state_only = False
    variational = True
    preset = "VAIL"


class VAILfO(AdversarialImitation):
    """Bottleneck discriminator on (s, s')."""

    state_only = True
    variational = True
    preset = "VAILfO"
