"""Start the MLflow UI on the project's store, bound to 127.0.0.1 unless told otherwise.

    .venv/bin/python -m mpl.records.ui [--port 5000] [--host 127.0.0.1] [--uri sqlite:///...]

It prints the address to open, then serves until Ctrl-C.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time

from mpl.records.tracking import default_store_uri, sqlite_path


def command(uri: str, host: str, port: int) -> list[str]:
    """The server for ``uri``. It serves the artifacts of runs logged through it; with a SQLite store they go
    beside the database (``<db folder>/mlartifacts``, where the project's runs keep theirs), not the cwd."""
    database = sqlite_path(uri)
    artifacts = ["--artifacts-destination", str(database.parent / "mlartifacts")] if database else []
    return [sys.executable, "-m", "mlflow", "server", "--backend-store-uri", uri, *artifacts,
            "--host", host, "--port", str(port), "--workers", "1"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--uri", default=default_store_uri(), help="tracking store (default: the project's outputs/mlflow.db)")
    parser.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1: this machine only)")
    parser.add_argument("--port", type=int, default=5000)
    args = parser.parse_args(argv)
    database = sqlite_path(args.uri)
    if database and not database.exists():
        print(f"note: {args.uri} does not exist yet; run an experiment first to fill it", file=sys.stderr)
    print(f"MLflow UI for {args.uri}\n  open http://{args.host}:{args.port}  (Ctrl-C stops it)", flush=True)
    env = {**os.environ, "MLFLOW_DISABLE_TELEMETRY": "true"}
    # The server starts workers of its own: run it in its own process group and stop the whole
    # group, so Ctrl-C or SIGTERM here never leaves a server behind.
    server = subprocess.Popen(command(args.uri, args.host, args.port), env=env, start_new_session=True)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    try:
        return server.wait()
    except (KeyboardInterrupt, SystemExit):
        return 0
    finally:
        stop_group(server)


def stop_group(server: subprocess.Popen, grace: float = 10.0) -> None:
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(server.pid, sig)
        except ProcessLookupError:
            return
        try:
            server.wait(timeout=grace)
            time.sleep(0.2)  # let the group's other members exit too
        except subprocess.TimeoutExpired:
            continue


if __name__ == "__main__":
    raise SystemExit(main())
