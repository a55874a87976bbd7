# The double-support service.
#
#   docker build -t double-support .                                  # the standard image (last stage)
#   docker build --target minimal -t double-support:minimal .         # FROM scratch, under 30 MB
#   docker run --rm -p 8080:8080 double-support                       # serves on 0.0.0.0:8080 inside
#
# Podman builds it too (`podman build --format docker ...`: the Docker format keeps the
# HEALTHCHECK). Built, run read-only and probed by `cargo xtask container` (xtask/src/container.rs),
# which CI runs; the final stage's contract (user, port, environment, healthcheck) is also checked
# against the binary by tests/it/deploy_contract.rs. docs/deploy.md has the commands and sizes.

# --- build: the same command CI's release build uses ---
FROM rust:1-bookworm AS build
WORKDIR /src
# The whole context, less what .dockerignore leaves out (.git, target/, fuzz/, docs, deploy/, CI):
# every workspace member and path dependency the manifest names (solver/, xtask/, ...), the
# assets the binary embeds and the targets Cargo.toml declares come along without a line here.
COPY . .
# Cache mounts (BuildKit, Buildah): the crates downloaded and the target directory survive
# between builds on one machine, so a rebuild compiles only the workspace's own crates. The
# target directory is a mount, not part of the layer: the binary is copied out to /out.
RUN --mount=type=cache,id=double-support-cargo-registry,target=/usr/local/cargo/registry,sharing=locked \
    --mount=type=cache,id=double-support-target,target=/src/target,sharing=locked \
    cargo build --release --locked --bin double-support \
 && install -D -m 0755 target/release/double-support /out/double-support

# --- the minimal image's whole filesystem: the binary, the shared libraries it links (as `ldd`
# lists them, the dynamic loader included), the CA bundle, and passwd/group naming uid 10001 ---
FROM build AS minimal-root
RUN set -eu; \
    mkdir -p /rootfs/usr/local/bin /rootfs/etc/ssl/certs; \
    cp /out/double-support /rootfs/usr/local/bin/double-support; \
    for lib in $(ldd /out/double-support | grep -o '/[^ ]*'); do cp -L --parents "$lib" /rootfs; done; \
    cp /etc/ssl/certs/ca-certificates.crt /rootfs/etc/ssl/certs/ca-certificates.crt; \
    echo 'double-support:x:10001:10001::/nonexistent:/usr/sbin/nologin' > /rootfs/etc/passwd; \
    echo 'double-support:x:10001:' > /rootfs/etc/group

# --- minimal: nothing but that root (no shell, no package manager, no /bin/sleep) ---
FROM scratch AS minimal
COPY --from=minimal-root /rootfs/ /
LABEL org.opencontainers.image.title="double-support (minimal)" \
      org.opencontainers.image.description="The double-support phase of walking as an HTTP/JSON service: the binary, the libraries it links and CA certificates only" \
      org.opencontainers.image.version="0.1.0" \
      org.opencontainers.image.licenses="MIT OR Apache-2.0"
USER 10001:10001
ENV DOUBLE_SUPPORT_BIND=0.0.0.0:8080 \
    DOUBLE_SUPPORT_LOG_FORMAT=json \
    RUST_LOG=info
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
    CMD ["/usr/local/bin/double-support", "healthcheck", "--address", "127.0.0.1:8080"]
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/double-support"]
CMD ["serve"]

# --- dask-worker: Python, Dask and the package, the image of deploy/dask/'s scheduler and
# workers (`docker build --target dask-worker -t double-support-dask .`; docs/distributed.md):
# the wheel built beside the binary, installed on the same slim Debian with its Python 3.11 and
# the Dask stack pinned by python/requirements-dask.txt ---
# pip (and cargo, under maturin) verify PyPI and crates.io with the build image's CA bundle, not
# pip's own certifi copy: the same authorities in a stock image, and a network whose proxy has its
# own authority (where the build image was given it) works as well. The bundle is copied aside
# first (/opt/build-ca.pem), because installing Python pulls in Debian's ca-certificates, whose
# setup rewrites /etc/ssl/certs/ca-certificates.crt; the worker image keeps no copy.
FROM build AS dask-wheel
RUN cp /etc/ssl/certs/ca-certificates.crt /opt/build-ca.pem \
 && apt-get update && apt-get install -y --no-install-recommends python3-venv \
 && python3 -m venv /venv \
 && PIP_CERT=/opt/build-ca.pem SSL_CERT_FILE=/opt/build-ca.pem CARGO_HTTP_CAINFO=/opt/build-ca.pem \
    /venv/bin/pip wheel --no-deps --wheel-dir /wheels ./python
FROM debian:bookworm-slim AS dask-worker
COPY --from=build /etc/ssl/certs/ca-certificates.crt /opt/build-ca.pem
RUN apt-get update && apt-get install -y --no-install-recommends python3 python3-venv \
 && rm -rf /var/lib/apt/lists/* \
 && python3 -m venv /opt/dask \
 && groupadd --system --gid 10001 dask \
 && useradd --system --uid 10001 --gid 10001 --no-create-home --home-dir /tmp --shell /usr/sbin/nologin dask
COPY --from=dask-wheel /wheels /wheels
COPY python/requirements-dask.txt /tmp/requirements-dask.txt
RUN PIP_CERT=/opt/build-ca.pem /opt/dask/bin/pip install --no-cache-dir -r /tmp/requirements-dask.txt \
        "$(ls /wheels/double_support-*.whl)[dask]" \
 && rm -rf /wheels /tmp/requirements-dask.txt /opt/build-ca.pem
# One solver thread per Dask thread (deploy/dask/'s workers run `--nthreads 1`).
ENV PATH=/opt/dask/bin:$PATH \
    RAYON_NUM_THREADS=1
USER 10001:10001
WORKDIR /tmp
CMD ["dask", "worker", "--help"]

# --- the standard image (the last stage: what `docker build .` gives): a slim Debian, a
# non-root user, the binary ---
FROM debian:bookworm-slim
RUN groupadd --system --gid 10001 double-support \
 && useradd --system --uid 10001 --gid 10001 --no-create-home --shell /usr/sbin/nologin double-support
COPY --from=build /out/double-support /usr/local/bin/double-support
LABEL org.opencontainers.image.title="double-support" \
      org.opencontainers.image.description="The double-support phase of walking as an HTTP/JSON service and a command line, on Debian bookworm-slim" \
      org.opencontainers.image.version="0.1.0" \
      org.opencontainers.image.licenses="MIT OR Apache-2.0"
# Where the source is and which commit are the build's, not the file's: `--label
# org.opencontainers.image.source=URL --label org.opencontainers.image.revision=COMMIT` (cargo
# xtask container passes the clone's origin and HEAD; the project names no public URL). Not
# ARG-expanded LABELs here: Buildah's layer cache ignores a changed ARG in a LABEL and keeps the
# old value (seen with Podman 4.3), while --label is always applied.
# Numeric, so Kubernetes' runAsNonRoot can verify it (deploy/kubernetes/deployment.yaml).
USER 10001:10001
ENV DOUBLE_SUPPORT_BIND=0.0.0.0:8080 \
    DOUBLE_SUPPORT_LOG_FORMAT=json \
    RUST_LOG=info
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
    CMD ["/usr/local/bin/double-support", "healthcheck", "--address", "127.0.0.1:8080"]
# SIGTERM: /readyz turns 503, the listener stays open for DOUBLE_SUPPORT_SHUTDOWN_GRACE (5 s),
# then the requests in flight finish (`docker stop -t 30` leaves room for the deadline).
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/double-support"]
CMD ["serve"]
