# A sweep spread over a CI matrix: each job runs one shard (--shard k/N, k = job index
# + 1), uploads its folder, and a merge job joins them (docs/sweeps.md).
name: sweep-matrix
on:
  workflow_dispatch:
    inputs:
      sweep:
        description: sweep file
        default: sweeps/ch3-payload-mass.toml
jobs:
  shard:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        shard: [1, 2, 3, 4]
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - run: cargo build --release --locked -p slung-harness --bin slung
      - name: run shard ${{ matrix.shard }} of ${{ strategy.job-total }}
        run: >
          target/release/slung sweep "${{ inputs.sweep }}"
          --out "out/shard-${{ matrix.shard }}"
          --shard "${{ matrix.shard }}/${{ strategy.job-total }}" --quiet
        # matrix.shard is strategy.job-index + 1: the 1-based k of --shard.
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.shard }}
          path: out/shard-${{ matrix.shard }}
  merge:
    needs: shard
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - run: cargo build --release --locked -p slung-harness --bin slung
      - uses: actions/download-artifact@v4
        with:
          path: out
          pattern: shard-*
      - run: target/release/slung sweep merge out/shard-* --out out/merged
      - uses: actions/upload-artifact@v4
        with:
          name: sweep-merged
          path: out/merged
