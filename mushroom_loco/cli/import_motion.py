"""``mushroom-loco import FILE... --out PATH``: convert reference-motion files of other projects
(APEX CSVs, LocoMuJoCo NPZs, AMP_for_hardware motions, ...) into validated trajectory datasets
(.npz), through the importers registry (``mushroom_loco.datasets.importers.registry.IMPORTERS``)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mushroom_loco.cli.common import CommandError, HelpFormatter, parse_key_values
from mushroom_loco.utils.command_line import output_location

REGISTRY_MODULE = "mushroom_loco.datasets.importers.registry"


def build_parser(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=prog,
        description=__doc__.replace("``", ""),
        epilog=f"'{prog} --list' lists the formats, their files and options.",
        formatter_class=HelpFormatter,
    )
    parser.add_argument("files", nargs="*", type=Path, metavar="FILE", help="motion files to convert")
    parser.add_argument(
        "--out",
        type=output_location,
        help="dataset file (.npz) for one FILE, or a folder (one <stem>.npz per FILE); required to convert",
    )
    parser.add_argument(
        "--format",
        default="auto",
        help="importer name (see --list); auto: the one whose file suffix FILE has, if only one has it",
    )
    parser.add_argument(
        "--option",
        action="append",
        metavar="KEY=VALUE",
        help="importer option (value as JSON), e.g. robot=go2 or frequency=50; repeatable",
    )
    parser.add_argument("--list", action="store_true", help="list the importers and exit")
    return parser


def main(argv: list[str], prog: str) -> int:
    parser = build_parser(prog)
    args = parser.parse_args(argv)
    importers = _importers()
    if args.list:
        for name in importers.names():
            importer = importers.get(name)
            options = ", ".join(f"{key}={value!r}" for key, value in importer.options.items())
            print(f"{name}: {importer.description}")
            print(f"    files: {' '.join(importer.suffixes)}; options: {options}")
        return 0
    if not args.files or args.out is None:
        parser.error("give FILE(s) and --out (or --list)")
    options = parse_key_values(args.option, "--option")
    outputs = _outputs(args.files, args.out)
    report = []
    for path, out in zip(args.files, outputs):
        importer = importers.get(_format_of(path, args.format, importers))
        report.append(convert(importer, path, out, options, guessed=args.format == "auto"))
    print(json.dumps(report if len(report) > 1 else report[0], indent=2))
    return 0


def convert(importer, path: Path, out: Path, options: dict, guessed: bool = False) -> dict:
    """Import ``path``, write it to ``out`` (``save_dataset`` validates) and read it back; ``guessed``:
    the importer was picked by the file's suffix, so a failure says how to pick another."""
    from mushroom_loco.datasets import DatasetError, load_dataset, save_dataset

    if not path.is_file():
        raise CommandError(f"no motion file at {path}")
    try:
        dataset = importer(path, **options)
        written = save_dataset(dataset, out)
        load_dataset(written)  # what was written validates on reading, too
    except (DatasetError, TypeError) as err:
        hint = ""
        if guessed and "--format" not in str(err):
            hint = (
                f" (the importer {importer.name!r} was guessed from the suffix {path.suffix}; "
                "another format: pass --format NAME, see --list)"
            )
        raise CommandError(f"{path} ({importer.name}): {err}{hint}") from None
    return {
        "path": str(written),
        "source": str(path),
        "importer": importer.name,
        "robot": dataset.robot,
        "samples": len(dataset),
        "trajectories": dataset.n_trajectories,
        "frequency": dataset.frequency,
    }


def _importers():
    import importlib

    try:
        return importlib.import_module(REGISTRY_MODULE).IMPORTERS
    except ModuleNotFoundError as err:
        if err.name != REGISTRY_MODULE:
            raise
        raise CommandError(
            f"this installation has no importers registry ({REGISTRY_MODULE}); "
            "python -m mushroom_loco.datasets.importers.apex converts APEX CSVs"
        ) from None


def _format_of(path: Path, name: str, importers) -> str:
    if name != "auto":
        if name not in importers:
            raise CommandError(f"unknown importer {name!r}; expected one of: {', '.join(importers.names())}")
        return name
    matches = [n for n in importers.names() if path.suffix.lower() in importers.get(n).suffixes]
    if len(matches) != 1:
        found = f"the importers {', '.join(matches)} read" if matches else "no importer reads"
        raise CommandError(f"{found} {path.suffix or 'suffix-less'} files; pass --format (see --list)")
    return matches[0]


def _outputs(files: list[Path], out: Path) -> list[Path]:
    if len(files) == 1 and not out.is_dir():
        return [out]
    if out.exists() and not out.is_dir():
        raise CommandError(f"--out {out} must be a folder for {len(files)} files")
    stems = [path.stem for path in files]
    if len(set(stems)) != len(stems):
        raise CommandError(f"two FILEs share a name, their datasets would overwrite each other: {stems}")
    return [out / f"{stem}.npz" for stem in stems]
