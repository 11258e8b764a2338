"""Static checks of the container image recipe, the compose file and the Kubernetes manifests.

No Docker engine or cluster is needed: the files are parsed, and the linters (hadolint,
kubernetes-validate) run when installed.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
DOCKER = ROOT / "docker"
K8S = DOCKER / "k8s"
PORT = 8000


def parse_dockerfile(text: str) -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) pairs, with continuations joined and comments dropped."""
    lines = [line for line in text.splitlines() if not line.lstrip().startswith("#")]
    joined = re.sub(r"\\\n\s*", " ", "\n".join(lines))
    pairs = []
    for line in joined.splitlines():
        if line.strip():
            keyword, _, args = line.strip().partition(" ")
            pairs.append((keyword.upper(), args.strip()))
    return pairs


def stages(instructions: list[tuple[str, str]]) -> list[list[tuple[str, str]]]:
    """Instructions grouped by build stage, each group starting with its FROM."""
    groups: list[list[tuple[str, str]]] = []
    for keyword, args in instructions:
        if keyword == "FROM":
            groups.append([])
        if groups:
            groups[-1].append((keyword, args))
    return groups


def resolve_base(from_args: str, instructions: list[tuple[str, str]]) -> str:
    """The image of a FROM, with ``${ARG}`` replaced by the ARG defaults given before it."""
    defaults = dict(
        args.split("=", 1) for keyword, args in instructions if keyword == "ARG" and "=" in args
    )
    image = from_args.split()[0]
    return re.sub(r"\$\{?(\w+)\}?", lambda m: defaults[m.group(1)], image)


def exec_form(args: str) -> list[str]:
    """The JSON array of an exec-form CMD; fails on shell form."""
    parsed = json.loads(args)
    assert isinstance(parsed, list), args
    return parsed


def shell_commands(stage: list[tuple[str, str]]) -> list[str]:
    """The commands of a stage's RUN instructions, each ``&&``-joined part on its own."""
    return [part.strip() for keyword, args in stage if keyword == "RUN"
            for part in args.split("&&")]


def seconds(duration: str) -> float:
    """A Docker or compose duration (``10s``, ``1m30s``) in seconds."""
    units = {"h": 3600, "m": 60, "s": 1, "ms": 1e-3}
    parts = re.findall(r"(\d+(?:\.\d+)?)(ms|h|m|s)", duration)
    assert parts and "".join(n + u for n, u in parts) == duration, duration
    return sum(float(n) * units[u] for n, u in parts)


def load_yaml(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


def tool(name: str) -> str | None:
    """Path of an executable on PATH or beside this interpreter (an unactivated venv)."""
    beside = Path(sys.executable).parent / name
    return shutil.which(name) or (str(beside) if beside.exists() else None)


def run_clean(*command: str) -> None:
    """Run a linter and fail with its report unless it exits 0."""
    run = subprocess.run(command, capture_output=True, text=True, check=False, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr


@pytest.fixture(scope="module")
def dockerfile() -> list[tuple[str, str]]:
    return parse_dockerfile((DOCKER / "Dockerfile").read_text())


@pytest.fixture(scope="module")
def runtime(dockerfile) -> list[tuple[str, str]]:
    return stages(dockerfile)[-1]


@pytest.fixture(scope="module")
def builder(dockerfile) -> list[tuple[str, str]]:
    return stages(dockerfile)[0]


@pytest.fixture(scope="module")
def dockerignore() -> list[str]:
    lines = (ROOT / ".dockerignore").read_text().splitlines()
    return [line.strip() for line in lines if line.strip() and not line.startswith("#")]


@pytest.fixture(scope="module")
def kustomization() -> dict:
    return load_yaml(K8S / "kustomization.yaml")


@pytest.fixture(scope="module")
def deployment() -> dict:
    return load_yaml(K8S / "deployment.yaml")


@pytest.fixture(scope="module")
def container(deployment) -> dict:
    (only,) = deployment["spec"]["template"]["spec"]["containers"]
    return only


@pytest.fixture(scope="module")
def job() -> dict:
    return load_yaml(K8S / "batch-job.yaml")


@pytest.fixture(scope="module")
def job_container(job) -> dict:
    (only,) = job["spec"]["template"]["spec"]["containers"]
    return only


def assert_restricted(pod: dict, container: dict) -> None:
    """The pod runs as a non-root user, unprivileged, on a read-only root with /tmp apart."""
    assert pod["securityContext"]["runAsNonRoot"] is True
    assert pod["securityContext"]["runAsUser"] != 0
    assert pod["securityContext"]["seccompProfile"]["type"] == "RuntimeDefault"
    context = container["securityContext"]
    assert context["allowPrivilegeEscalation"] is False
    assert context["capabilities"]["drop"] == ["ALL"]
    assert context["readOnlyRootFilesystem"] is True
    (tmp,) = (m for m in container["volumeMounts"] if m["mountPath"] == "/tmp")
    volumes = {volume["name"]: volume for volume in pod["volumes"]}
    assert "emptyDir" in volumes[tmp["name"]]


# --- Dockerfile -------------------------------------------------------------------------------


def test_image_is_multi_stage_on_a_pinned_slim_python(dockerfile):
    froms = [args for keyword, args in dockerfile if keyword == "FROM"]
    assert len(froms) >= 2
    for args in froms:
        assert re.fullmatch(r"python:3\.11\.\d+-slim(-\w+)?", resolve_base(args, dockerfile))
    assert " AS builder" in froms[0]


def test_runtime_copies_the_build_result_and_installs_no_packages(runtime):
    assert any(k == "COPY" and args.startswith("--from=builder") for k, args in runtime)
    assert not any(k == "RUN" and "apt-get" in args for k, args in runtime)


def test_builder_leaves_no_apt_lists(dockerfile):
    for stage in stages(dockerfile):
        for keyword, args in stage:
            if keyword == "RUN" and "apt-get install" in args:
                assert "rm -rf /var/lib/apt/lists/*" in args


def test_runtime_runs_the_service_as_non_root_in_exec_form(runtime):
    keywords = [keyword for keyword, _ in runtime]
    assert keywords.count("CMD") == 1
    assert "USER" in keywords
    assert keywords.index("USER") < keywords.index("CMD")
    user = dict(runtime)["USER"].split(":")[0]
    assert user not in {"root", "0"}
    assert exec_form(dict(runtime)["CMD"]) == [
        "camber-service", "--host", "0.0.0.0", "--port", str(PORT),
    ]


def test_runtime_exposes_the_port_and_checks_healthz_without_curl(runtime):
    instructions = dict(runtime)
    assert instructions["EXPOSE"].split() == [str(PORT)]
    options, _, command = instructions["HEALTHCHECK"].partition("CMD ")
    assert "--interval=" in options
    probe = exec_form(command)
    assert probe[:2] == ["python", "-c"]
    assert f"127.0.0.1:{PORT}/healthz" in probe[2]


def test_runtime_environment(runtime):
    env = " ".join(args for keyword, args in runtime if keyword == "ENV")
    assert "PYTHONDONTWRITEBYTECODE=1" in env
    assert "PYTHONUNBUFFERED=1" in env
    assert re.search(r"\bCAMBER_\w+=", env)


def test_dockerignore_keeps_the_context_to_the_sources(dockerignore):
    assert dockerignore[0] == "*"  # allow-list: .git, .venv and tests never reach the daemon
    for needed in ("pyproject.toml", "setup.py", "core/", "service/"):
        assert f"!{needed}" in dockerignore
    # An editable install's C and module beside the sources: the image builds its own.
    assert {"core/*.c", "core/*.so"} <= set(dockerignore)


def test_builder_copies_every_build_file_the_context_lets_through(builder, dockerignore):
    copied = {path.rstrip("/") for keyword, args in builder if keyword == "COPY"
              for path in args.split()[:-1]}
    # setup.py compiles the kernels: without it the wheel would be pure Python, and broken.
    assert copied == {"pyproject.toml", "setup.py", "README.md", "core", "service"}
    for path in copied:
        assert f"!{path}" in dockerignore or f"!{path}/" in dockerignore


def test_builder_installs_the_wheel_it_built_with_the_service_extra(builder):
    commands = shell_commands(builder)
    (wheel,) = (c for c in commands if c.startswith("pip wheel"))
    assert "--no-deps" in wheel.split() and wheel.split()[-1] == "."
    wheel_dir = re.search(r"--wheel-dir[= ](\S+)", wheel).group(1)
    assert any(f"{wheel_dir}/camberline-*.whl" in c for c in commands)
    (install,) = (c for c in commands if c.startswith("pip install"))
    assert install.endswith('[service]"')  # the wheel's path, with the service's extra
    assert commands.index(wheel) < commands.index(install)


def test_shipped_venv_is_byte_compiled_then_read_only(builder, runtime):
    commands = shell_commands(builder)
    (install,) = (c for c in commands if c.startswith("pip install"))
    (compiled,) = (c for c in commands if "-m compileall" in c)
    # Again (-f), by hash rather than by the sources' times, which a copy between stages need
    # not keep: a stale-looking module would be compiled again at start, and not saved.
    assert "/opt/venv" in compiled and "checked-hash" in compiled and "-f" in compiled.split()
    (frozen,) = (c for c in commands if c.startswith("chmod"))
    assert frozen == "chmod -R a-w /opt/venv"
    assert commands.index(install) < commands.index(compiled) < commands.index(frozen)
    copies = [args for keyword, args in runtime if keyword == "COPY"]
    assert copies == ["--from=builder /opt/venv /opt/venv"]  # as built: no --chown, no --chmod


def test_nothing_compiles_at_run_time(dockerfile, builder, runtime, container, job_container):
    assert "numba" not in (DOCKER / "Dockerfile").read_text().lower()
    (service,) = load_yaml(DOCKER / "compose.yaml")["services"].values()
    names = {
        *re.findall(r"\b(\w+)=", " ".join(a for k, a in dockerfile if k == "ENV")),
        *service["environment"],
        *(variable["name"] for variable in container["env"]),
        *(variable["name"] for variable in job_container["env"]),
    }
    assert not {name for name in names if name.startswith("NUMBA")}
    # The compilers are the builder's alone; the runtime installs nothing (checked above).
    assert any("gcc" in c for c in shell_commands(builder))
    assert not any("gcc" in args for keyword, args in runtime)


def test_healthcheck_waits_seconds_not_a_compile(runtime):
    options = dict(runtime)["HEALTHCHECK"].partition("CMD ")[0]
    start = re.search(r"--start-period=(\S+)", options).group(1)
    (service,) = load_yaml(DOCKER / "compose.yaml")["services"].values()
    assert service["healthcheck"]["start_period"] == start
    assert 5 <= seconds(start) <= 15


def test_hadolint_passes():
    hadolint = tool("hadolint")
    if hadolint is None:
        pytest.skip("hadolint not installed")
    run_clean(hadolint, str(DOCKER / "Dockerfile"))


# --- compose ----------------------------------------------------------------------------------


def test_compose_builds_the_image_and_runs_it_locked_down():
    (service,) = load_yaml(DOCKER / "compose.yaml")["services"].values()
    build = service["build"]
    assert (DOCKER / build["context"] / build["dockerfile"]).resolve() == DOCKER / "Dockerfile"
    assert any(port.endswith(f":{PORT}") for port in service["ports"])
    assert any("/healthz" in part for part in service["healthcheck"]["test"])
    assert service["restart"] in {"always", "unless-stopped", "on-failure"}
    assert service["read_only"] is True
    assert any(mount.split(":")[0] == "/tmp" for mount in service["tmpfs"])
    assert service["cap_drop"] == ["ALL"]
    assert {"cpus", "memory"} <= set(service["deploy"]["resources"]["limits"])
    assert all(name.startswith("CAMBER_") for name in service["environment"])


def test_camber_variables_name_real_settings(runtime, container):
    settings = pytest.importorskip("camberline.service.api.settings").Settings
    (service,) = load_yaml(DOCKER / "compose.yaml")["services"].values()
    env = " ".join(args for keyword, args in runtime if keyword == "ENV")
    names = {
        *re.findall(r"\b(CAMBER_\w+)=", env),
        *service["environment"],
        *(variable["name"] for variable in container["env"]),
    }
    known = {f"CAMBER_{field.upper()}" for field in settings.model_fields}
    assert names
    assert names <= known  # pydantic-settings silently ignores a misspelt variable


# --- Kubernetes -------------------------------------------------------------------------------


def test_kustomization_lists_the_manifests(kustomization):
    assert sorted(kustomization["resources"]) == ["deployment.yaml", "hpa.yaml", "service.yaml"]


def test_startup_probe_gives_seconds_not_a_compile(container):
    probe = container["startupProbe"]
    assert probe["httpGet"]["path"] == "/healthz"
    # The service answers in seconds (bench/startup.py); a minute would hide a broken start.
    assert 10 <= probe["periodSeconds"] * probe["failureThreshold"] <= 30


def test_probes_hit_healthz_and_readyz_on_the_container_port(container):
    (port,) = container["ports"]
    assert port["containerPort"] == PORT
    assert container["livenessProbe"]["httpGet"]["path"] == "/healthz"
    assert container["readinessProbe"]["httpGet"]["path"] == "/readyz"
    for probe in ("livenessProbe", "readinessProbe"):
        assert container[probe]["httpGet"]["port"] in {port["name"], PORT}


def test_requests_equal_limits(container):
    resources = container["resources"]
    assert set(resources["requests"]) == {"cpu", "memory"}
    assert resources["requests"] == resources["limits"]


def test_restricted_security_context(deployment, container):
    assert_restricted(deployment["spec"]["template"]["spec"], container)


def test_runtime_user_matches_the_pod_user(runtime, deployment):
    pod = deployment["spec"]["template"]["spec"]["securityContext"]
    assert dict(runtime)["USER"] == f"{pod['runAsUser']}:{pod['runAsGroup']}"


def test_service_routes_to_the_pods(deployment, container):
    service = load_yaml(K8S / "service.yaml")
    assert service["spec"]["type"] == "ClusterIP"
    labels = deployment["spec"]["template"]["metadata"]["labels"]
    assert service["spec"]["selector"].items() <= labels.items()
    assert deployment["spec"]["selector"]["matchLabels"].items() <= labels.items()
    (port,) = service["spec"]["ports"]
    assert port["targetPort"] in {p["name"] for p in container["ports"]}


def test_hpa_scales_the_deployment_on_cpu(deployment):
    hpa = load_yaml(K8S / "hpa.yaml")
    assert hpa["apiVersion"] == "autoscaling/v2"
    target = hpa["spec"]["scaleTargetRef"]
    assert (target["apiVersion"], target["kind"], target["name"]) == (
        deployment["apiVersion"], deployment["kind"], deployment["metadata"]["name"],
    )
    assert 1 <= hpa["spec"]["minReplicas"] <= hpa["spec"]["maxReplicas"]
    (metric,) = hpa["spec"]["metrics"]
    assert metric["resource"]["name"] == "cpu"
    assert metric["resource"]["target"]["type"] == "Utilization"


def test_kubernetes_validate_passes(kustomization):
    validate = tool("kubernetes-validate")
    if validate is None:
        pytest.skip("kubernetes-validate not installed")
    files = [str(K8S / name) for name in [*kustomization["resources"], "batch-job.yaml"]]
    run_clean(validate, "--strict", *files)


# --- Kubernetes batch Job ---------------------------------------------------------------------


def test_job_is_indexed_with_one_shard_per_completion(job, job_container):
    spec = job["spec"]
    assert (job["apiVersion"], job["kind"]) == ("batch/v1", "Job")
    assert spec["completionMode"] == "Indexed"
    assert spec["parallelism"] == spec["completions"] > 1
    args = job_container["args"]
    assert job_container["command"] == ["camber"] and args[:2] == ["batch", "/data/in"]
    index = "$(JOB_COMPLETION_INDEX)"
    assert args[args.index("--shard") + 1] == f"{index}/{spec['completions']}"
    assert args[args.index("--out") + 1] == f"/data/out/results-{index}.jsonl"


def test_job_declares_the_index_it_expands(job_container):
    # $(VAR) in args expands only variables declared in the container's env.
    (variable,) = (v for v in job_container["env"] if v["name"] == "JOB_COMPLETION_INDEX")
    assert variable["valueFrom"]["fieldRef"]["fieldPath"] == (
        "metadata.annotations['batch.kubernetes.io/job-completion-index']")


def test_job_runs_the_service_image_locked_down(job, job_container, container):
    assert job_container["image"] == container["image"]
    pod = job["spec"]["template"]["spec"]
    assert_restricted(pod, job_container)
    assert pod["restartPolicy"] in {"OnFailure", "Never"}  # a Job's pods must not run for ever


def test_job_workers_match_its_cpus(job_container):
    resources = job_container["resources"]
    assert resources["requests"] == resources["limits"]
    args = job_container["args"]
    # The container sees the node's CPU count, so the default (one per CPU) would overcommit.
    assert int(args[args.index("--workers") + 1]) == int(resources["limits"]["cpu"])


def test_job_reads_and_writes_a_claimed_volume(job, job_container):
    (data,) = (m for m in job_container["volumeMounts"] if m["mountPath"] == "/data")
    volumes = {volume["name"]: volume for volume in job["spec"]["template"]["spec"]["volumes"]}
    assert volumes[data["name"]]["persistentVolumeClaim"]["claimName"]
