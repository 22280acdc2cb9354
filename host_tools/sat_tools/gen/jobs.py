"""One function per sat-gen job, each returning the exit status (0 fresh or written, 1 stale
or an image of another source); bad input raises ValueError or OSError (cli.py turns them into
one line, exit 2)."""
from __future__ import annotations

import pathlib
import sys

from ..command_line import input_file, output_file
from ..model import bench_csv, params
from ..version import package_version
from . import repo, tables_c


def a2l(args) -> int:
    """sat-gen a2l: the A2L of a linked image, checked against this source's map."""
    from ..spec import xcp_map
    from . import a2l as gen_a2l

    lay = xcp_map.layout()
    image = gen_a2l.read_map(args.elf, tuple(tb.lut for tb in lay.tables))
    diff = gen_a2l.mismatch(image, lay, package_version())
    if diff:
        print(f"sat-gen: {args.elf}: not an image of this source: {diff}", file=sys.stderr)
        return 1
    text = gen_a2l.render(image, lay, args.cmd_id, args.res_id, args.baudrate,
                          args.seed_key_function)
    if args.output is None:
        if args.check:
            raise ValueError("a2l --check needs -o FILE.a2l")
        sys.stdout.write(text)
        return 0
    return 0 if repo.emit(args.output.resolve(), text, args.check, repo.default_root()) else 1




def measured(args) -> int:
    """sat-gen measured: a model-3 table from a bench CSV."""
    if not args.name.isidentifier():
        raise ValueError(f"--name {args.name!r} is not a C identifier")
    cmd = (f"sat-gen measured {args.csv} --name {args.name} -o {args.output}"
           + (f" --max-error {args.max_error:g}" if args.max_error is not None else "")
           + (f" --max-error-Nm {args.max_error_Nm:g}" if args.max_error_Nm is not None else ""))
    text = tables_c.render_measured_csv(input_file(str(args.csv)), args.name, args.max_error,
                                        args.max_error_Nm, cmd, str(args.csv))
    return 0 if repo.emit(args.output.resolve(), text, args.check, repo.default_root()) else 1


def synthetic_csv(args) -> int:
    """sat-gen synthetic-csv: bench points of model 0 of a built-in set plus seeded noise."""
    tires = params.builtin_tires()
    if not 0 <= args.tire < len(tires):
        raise ValueError(f"--tire {args.tire}: the catalogue has slots 0..{len(tires) - 1}")
    if not (args.to_deg > 0 and args.step_deg > 0 and args.noise_Nm >= 0):
        raise ValueError("--to-deg and --step-deg must be > 0, --noise-Nm >= 0")
    cmd = (f"sat-gen synthetic-csv -o {args.output} --tire {args.tire} --to-deg {args.to_deg:g} "
           f"--step-deg {args.step_deg:g} --noise-Nm {args.noise_Nm:g} --seed {args.seed}")
    text = bench_csv.synthetic_csv(tires[args.tire], args.to_deg, args.step_deg, args.noise_Nm,
                                   args.seed, cmd)
    return 0 if repo.emit(args.output.resolve(), text, args.check, repo.default_root()) else 1


def repository(args, job: str) -> int:
    """A repository job (repo.JOBS), or all of them: their files written, or checked."""
    root = args.root.resolve() if args.root else repo.default_root()
    if root is None or not repo.is_checkout(root):
        raise ValueError(f"{root or pathlib.Path.cwd()} is not a checkout of the repository "
                         "(no firmware/can/sat_ecu.dbc): pass --root DIR")
    ok = True
    for name in (repo.JOBS if job == "all" else (job,)):
        for path, text in repo.outputs(name, root):
            ok &= repo.emit(path, text, args.check, root)
    return 0 if ok else 1


def run(args) -> int:
    """The job args.job (every repository job when none is given)."""
    job = args.job or "all"
    if job in ("measured", "synthetic-csv", "a2l") and args.output is not None:
        output_file(args.output, "-o")  # an output file's folder is never made
    if job == "measured":
        return measured(args)
    if job == "synthetic-csv":
        return synthetic_csv(args)
    if job == "a2l":
        return a2l(args)
    return repository(args, job)
