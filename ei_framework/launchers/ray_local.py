"""The callback of ``hydra/launcher=ray_local``: keep the sweep's in-process Ray on the loopback address.

``ray.init(_node_ip_address="127.0.0.1")`` is not enough on Linux: Ray replaces a loopback node address by
the machine's reachable one (``resolve_ip_for_localhost``), and its gRPC servers (GCS, raylet, workers)
then listen on every interface. With ``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0`` Ray treats the machine as a
single-node, local-only cluster, as it does on a laptop: the node address stays 127.0.0.1 and every Ray
process listens on it alone (checked with ``ss -ltnp`` under ray 2.61). The variable must be set in the
launching process before ``ray.init``, which a YAML value cannot do and a launcher subclass may not (Hydra
instantiates launchers only from the ``hydra_plugins`` package), so a callback sets it at the start of the
sweep, before the launcher starts Ray. Usage statistics are switched off too: a sweep reports to no one.
"""

from __future__ import annotations

import os
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

# Set unless the caller already chose (RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=1 restores Ray's default).
LOCAL_ONLY_ENVIRONMENT = {
    "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",
    "RAY_USAGE_STATS_ENABLED": "0",
}


class LocalOnlyRay(Callback):
    """Sets Ray's local-only environment in the main process when a sweep starts."""

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        """Runs before the sweeper and its launcher, hence before ``ray.init``."""
        for name, value in LOCAL_ONLY_ENVIRONMENT.items():
            os.environ.setdefault(name, value)
