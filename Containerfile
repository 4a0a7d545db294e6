# washboard on Debian 13, for CI systems and nightly jobs that use containers. Its steps are
# scripts/setup.sh's (the one list of packages): the image holds the packages and the built
# program; running it makes the report into the mounted out/.
#
#   podman build -t washboard -f Containerfile .      (or docker build)
#   mkdir -p out && podman run --rm -v "$PWD/out:/washboard/out" washboard
#
# The test suite in it: `podman run --rm --privileged washboard bash scripts/setup.sh test`
# (installs the test packages first; some tests make mount namespaces and device nodes).
# Where no container engine runs, scripts/try-distro.sh trixie checks the same steps in a
# Debian 13 root file system made with debootstrap (this recipe itself has not been built).
FROM debian:trixie

WORKDIR /washboard
COPY . .
# As root, so setup.sh needs no sudo. The package lists go; a later `setup.sh run` finds
# every package installed and asks apt nothing.
RUN bash scripts/setup.sh build && rm -rf /var/lib/apt/lists/*
CMD ["bash", "scripts/setup.sh", "run"]
