"""The Typer application. Each subcommand lives in its own module and registers itself here."""

from __future__ import annotations

import typer

from afford import __version__

app = typer.Typer(
    name="afford",
    help=(
        "Task-and-motion planning with learned affordances.\n\n"
        "Learn affordance models with `afford learn`, plan and execute one episode with "
        "`afford plan --task N --seed S`, and reproduce the paper's table with "
        "`afford evaluate --task all`."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"afford {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Task-and-motion planning with learned affordances."""


def main() -> None:
    app()
