"""Entry point: ``python run.py [+experiment=NAME] [key=value ...]`` (see README.md and docs/)."""

import hydra
from omegaconf import DictConfig

from mpl.jobs.app import main as run_job


@hydra.main(version_base="1.3", config_path="conf", config_name="config")
def main(cfg: DictConfig) -> None:
    run_job(cfg)


if __name__ == "__main__":
    main()
