"""`eacorl` command line, in the habits of Isaac Lab / rsl_rl scripts: --task, --preset, --seed, --out, and
trailing `section.field=value` overrides of the typed config (e.g. `evolution.population_size=8`)."""

from __future__ import annotations

import argparse
import sys

from eacorl.play.headless import default_gl_backend

# MuJoCo fixes its OpenGL backend when first imported (the commands import it): without a display, default
# to offscreen software rendering, so that `eacorl play` and `eacorl compare` render on a headless machine.
default_gl_backend()

from eacorl import __version__  # noqa: E402
from eacorl.cli import (  # noqa: E402
    benchmark_cmd,
    commands,
    compare_cmd,
    inspect,
    play_cmd,
    report_cmd,
    verify_cmd,
)
from eacorl.config.schema import ConfigError  # noqa: E402
from eacorl.design.design_space import DesignError  # noqa: E402
from eacorl.utils.failures import JobsFailed  # noqa: E402
from eacorl.utils.protocols import API_VERSION  # noqa: E402

TASK_HELP = (
    "task to co-design for: a registered name (chinup, gearlift, or one an installed package adds to the "
    "entry point group eacorl.tasks) or an import path module:attribute of a TaskDef "
    "(docs/howto/your-own-task.md)"
)


def add_run_arguments(parser: argparse.ArgumentParser, default_preset: str | None) -> None:
    parser.add_argument("--task", default="chinup", help=TASK_HELP)
    parser.add_argument(
        "--preset",
        default=default_preset,
        help="preset of the task's config: a name (chinup: quick, paper; gearlift: default) or a .yaml file",
    )
    parser.add_argument("--config", dest="config_file", default=None, help="YAML file of config fields")
    parser.add_argument("--seed", type=int, default=None, help="random seed (config: seed)")
    parser.add_argument(
        "--device", default=None, help="torch device for PPO: cpu or cuda[:N] (config: device)"
    )
    parser.add_argument(
        "--num_envs", type=int, default=None, help="number of environments (config: env.num_envs)"
    )
    parser.add_argument(
        "overrides",
        nargs="*",
        metavar="section.field=value",
        help="config overrides, e.g. evolution.generations=4 ppo.learning_rate=3e-4",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="eacorl", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--version",
        action="version",
        version=f"eacorl {__version__} (extension API {API_VERSION})",
        help="print eacorl's version and the version of its extension protocols, and exit",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser(
        "codesign",
        help="run a co-design (EA-CoRL, PT-FT or the fixed-design reference)",
        description="Run Algorithm 1 of SPEC.md and write a run folder.",
    )
    add_run_arguments(p, default_preset=None)
    p.add_argument(
        "--method",
        default=None,
        help="co-design method: ea-corl, pt-ft, fixed, random-search, or one a package registers "
        "(config: codesign.method)",
    )
    p.add_argument("--out", default=None, help="run folder (default: runs/<task>_<method>_s<seed>_<time>)")
    p.set_defaults(func=commands.codesign)

    p = sub.add_parser(
        "resume",
        help="continue a killed run from its last completed generation",
        description="Resume RUN from its saved config.yaml and last checkpoint.",
    )
    p.add_argument("run", help="run folder")
    p.set_defaults(func=commands.resume)

    p = sub.add_parser(
        "sweep",
        help="fitness of a run's best policy over a grid of designs, or a task's oracle",
        description="Evaluate RUN's best policy over a grid of two design groups (the others at "
        "the best design), or with --oracle compute a validation task's known optimum.",
    )
    p.add_argument(
        "items",
        nargs="*",
        metavar="RUN | section.field=value",
        help="the run folder; with --oracle instead, config overrides of the task's config",
    )
    p.add_argument(
        "--grid", default=None, help="groups to vary: 'a,b', several 'a,b;c,d', or 'all' pairs (default)"
    )
    p.add_argument(
        "--resolution",
        type=int,
        default=None,
        help="grid points per group (default: 7 for a run, the oracle's own for --oracle)",
    )
    p.add_argument(
        "--oracle",
        action="store_true",
        help="compute the task's optimum by its independent method (gearlift) and print it",
    )
    p.add_argument("--task", default=None, help="task of --oracle (e.g. gearlift; names as for codesign)")
    p.add_argument("--preset", default=None, help="preset of --oracle's task config")
    p.add_argument("--config", dest="config_file", default=None, help="YAML file of --oracle's config fields")
    p.set_defaults(func=commands.sweep)

    p = sub.add_parser(
        "config",
        help="print the resolved config of a task and preset, with overrides",
        description="Print the resolved run config as YAML (what config.yaml of a run would hold).",
    )
    add_run_arguments(p, default_preset=None)
    p.set_defaults(func=commands.print_config)

    p = sub.add_parser(
        "gears",
        help="print a design in hardware units (gear ratios, pitches, lengths, masses, springs, limits)",
        description="Turn design factors into hardware values with their units, and joint limits.",
    )
    p.add_argument(
        "--design",
        required=True,
        help="factors, one per group in order (e.g. 2,1,1.5,3) or by name (leg=2,shoulder=1,...)",
    )
    p.add_argument("--robot", default="rh5", help="shipped robot name or design map path (default: rh5)")
    p.add_argument(
        "--torque-limit-scale",
        type=float,
        default=1.0,
        help="every default torque limit times this, as design.torque_limit_scale (chinup-weak: 0.5)",
    )
    p.set_defaults(func=commands.gears)

    inspect.add_parser(sub)
    compare_cmd.add_parser(sub)
    benchmark_cmd.add_parser(sub)
    report_cmd.add_parser(sub)
    play_cmd.add_parser(sub)
    verify_cmd.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ConfigError, DesignError, FloatingPointError, JobsFailed) as err:
        print(f"eacorl {args.command}: error: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print(
            f"eacorl {args.command}: interrupted; completed generations are saved (eacorl resume RUN)",
            file=sys.stderr,
        )
        return 130


if __name__ == "__main__":
    sys.exit(main())
