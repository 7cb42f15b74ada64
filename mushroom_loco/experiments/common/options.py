"""Hyper-parameters as command-line options: the fields of config dataclasses exposed as keyword
arguments ``<prefix><field>`` of an experiment function (tuples as comma-separated strings, e.g.
``policy_actor_hidden="512,256"``), typed so that experiment_launcher's argparse reads them."""

import dataclasses
import difflib
import inspect
import typing
from collections.abc import Callable, Iterable

from mushroom_loco.utils.errors import OptionError

# how alike a label must be to an option's name to count as its typo (difflib's ratio: 2·matches /
# total length; "seeed" ~ "seed" 0.89, "n_epocs" ~ "n_epochs" 0.93, the launchers' "gait" ~ nothing)
TYPO_CUTOFF = 0.8


class HyperParameters:
    """Options ``<prefix><field>`` for every field of each config; defaults are the given instances'.

    Args:
        configs (dict): {prefix: default config instance}, e.g. {"ppo_": PPOConfig()}.
    """

    def __init__(self, configs: dict[str, object]) -> None:
        self.configs = configs
        self.parameters = self._parameters()

    def _parameters(self) -> list[inspect.Parameter]:
        params = []
        for prefix, defaults in self.configs.items():
            hints = typing.get_type_hints(type(defaults))
            for field in dataclasses.fields(defaults):
                kind, value = hints[field.name], getattr(defaults, field.name)
                if typing.get_origin(kind) is tuple:
                    kind, value = str, ",".join(str(v) for v in value)
                elif kind not in (str, int, float, bool):
                    raise TypeError(
                        f"{type(defaults).__name__}.{field.name}: {kind} has no command-line form"
                    )
                params.append(
                    inspect.Parameter(
                        prefix + field.name, inspect.Parameter.KEYWORD_ONLY, default=value, annotation=kind
                    )
                )
        return params

    def help(self) -> dict[str, str]:
        """One line of help per option: the config field's ``metadata["help"]`` (empty if it has none),
        tuples marked as comma-separated. Command lines (``--help``) show it."""
        texts = {}
        for prefix, defaults in self.configs.items():
            hints = typing.get_type_hints(type(defaults))
            for field in dataclasses.fields(defaults):
                text = field.metadata.get("help", "")
                if typing.get_origin(hints[field.name]) is tuple:
                    text = f"{text} (comma-separated)" if text else "comma-separated"
                texts[prefix + field.name] = text
        return texts

    def split(self, options: dict, known: Iterable[str] = ()) -> tuple[dict, dict]:
        """(every hyper-parameter, given or else its default; the labels) from an experiment's options.

        A keyword with a hyper-parameter prefix, or named like a config field without its prefix
        (``actor_hidden`` for ``policy_actor_hidden``), is a typo, not a label; so is one spelled
        nearly like an option (``known``: the experiment's own, or a hyper-parameter): ``n_epocs``
        would otherwise be recorded as a label while the run goes on with the default.
        """
        defaults = {p.name: p.default for p in self.parameters}
        fields = {f.name for config in self.configs.values() for f in dataclasses.fields(config)}
        typos = [
            k for k in options if k not in defaults and (k.startswith(tuple(self.configs)) or k in fields)
        ]
        if typos:
            close = difflib.get_close_matches(typos[0], list(defaults), n=1, cutoff=0.0)
            raise OptionError(
                f"unknown hyper-parameters {typos}; did you mean {close[0]!r}? "
                f"Expected one of: {', '.join(defaults)}"
            )
        names = [*known, *defaults]
        for key in options:
            if key in defaults or key in names:
                continue
            close = difflib.get_close_matches(key, names, n=1, cutoff=TYPO_CUTOFF)
            if close:
                raise OptionError(
                    f"unknown option {key!r}: did you mean {close[0]!r}? (an option, not a label)"
                )
        hyper = {name: options.get(name, default) for name, default in defaults.items()}
        return hyper, {k: v for k, v in options.items() if k not in defaults}

    def config(self, prefix: str, hyper: dict):
        """The config of ``prefix`` from the hyper-parameters (tuples parsed back)."""
        defaults = self.configs[prefix]
        hints = typing.get_type_hints(type(defaults))
        values = {}
        for field in dataclasses.fields(defaults):
            value = hyper[prefix + field.name]
            if typing.get_origin(hints[field.name]) is tuple and isinstance(value, str):
                value = parse_tuple(prefix + field.name, value, typing.get_args(hints[field.name])[0])
            values[field.name] = value
        return type(defaults)(**values)

    def expose(self, function: Callable) -> None:
        """Show the hyper-parameters in ``function``'s signature (before its ``**options``), so that
        experiment_launcher's argparse offers them, and their help in ``function.hyper_parameter_help``;
        ``function`` takes them through ``options``."""
        signature = inspect.signature(function)
        parameters = list(signature.parameters.values())
        function.__signature__ = signature.replace(
            parameters=[*parameters[:-1], *self.parameters, parameters[-1]]
        )
        function.__annotations__ = {
            **function.__annotations__,
            **{p.name: p.annotation for p in self.parameters},
        }
        function.hyper_parameter_help = self.help()  # read by the command lines' --help


def parse_tuple(name: str, text: str, item: type) -> tuple:
    try:
        return tuple(item(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise ValueError(f"{name} is comma-separated {item.__name__}s like '512,256', got {text!r}") from None
