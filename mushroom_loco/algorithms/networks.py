"""Multilayer perceptrons with the constructor mushroom-rl's ``TorchApproximator`` expects."""

from __future__ import annotations

import torch
import torch.nn as nn

from mushroom_loco.registry import Registry

ACTIVATIONS: Registry[type[nn.Module]] = Registry("activation")
for _name, _module in (("tanh", nn.Tanh), ("relu", nn.ReLU), ("elu", nn.ELU), ("leaky_relu", nn.LeakyReLU)):
    ACTIVATIONS.register(_name, _module)


def mlp(n_input: int, n_output: int, hidden: tuple[int, ...], activation: str = "tanh") -> nn.Sequential:
    """Linear → activation blocks, then a linear output layer (no output activation)."""
    activation_cls = ACTIVATIONS.get(activation)
    layers: list[nn.Module] = []
    sizes = (n_input, *hidden)
    for n_in, n_out in zip(sizes[:-1], sizes[1:]):
        layers += [nn.Linear(n_in, n_out), activation_cls()]
    layers.append(nn.Linear(sizes[-1], n_output))
    return nn.Sequential(*layers)


class MLPNetwork(nn.Module):
    """``network(input_shape, output_shape, hidden=..., activation=...)`` for mushroom-rl regressors.

    The output layer starts small so a Gaussian policy's initial mean is near zero. A
    ``standardizer`` module (e.g. one ``RunningStandardizer`` shared by a policy and its critic, as
    the thesis's code does) is applied to the inputs first; its statistics are updated by its owner.
    """

    def __init__(
        self,
        input_shape: tuple[int, ...],
        output_shape: tuple[int, ...],
        hidden: tuple[int, ...] = (512, 256),
        activation: str = "tanh",
        output_gain: float = 0.01,
        standardizer: nn.Module | None = None,
        **kwargs,
    ) -> None:
        super().__init__()
        self.standardizer = standardizer
        self.net = mlp(input_shape[-1], output_shape[0], tuple(hidden), activation)
        nn.init.orthogonal_(self.net[-1].weight, gain=output_gain)
        nn.init.zeros_(self.net[-1].bias)

    def forward(self, state: torch.Tensor, *args, **kwargs) -> torch.Tensor:
        state = state.float()
        standardizer = getattr(self, "standardizer", None)  # networks pickled before it existed lack it
        if standardizer is not None:
            state = standardizer(state)
        return self.net(state)
