# The image docs/kubernetes/render-job.yaml runs: Debian 12 with the gesture program on PATH and its data
# (robots/, animations/, models/) in /opt/gesture, run as the non-root user gesture (uid 1000). docs/image.md.
#   podman build -f Containerfile -t registry.example.org/gesture:latest .     (or docker build)
# tests/container/build_rootfs.sh (ctest -L container) carries out these same instructions in an mmdebstrap root
# filesystem and renders a batch shard in it: it knows FROM, ENV, COPY . DIR, RUN, USER, WORKDIR, ENTRYPOINT and
# CMD in the forms written here (JSON arrays for ENTRYPOINT/CMD), and fails on anything else.
FROM debian:12
ENV LANG=C.UTF-8
COPY . /usr/src/gesture
RUN /usr/src/gesture/container/setup-in-image.sh /opt/gesture gesture 1000 && rm -rf /usr/src/gesture
USER gesture
WORKDIR /data
ENTRYPOINT ["gesture"]
CMD ["--help"]
