# Sourced by the end-to-end tests: waits bounded by a count and by what they wait on,
# never a guessed sleep that a loaded machine may not keep.

# workers_gone STORE: every `metapg worker --store STORE` has exited. Workers die with their
# coordinator (PR_SET_PDEATHSIG), which the kernel delivers asynchronously. 30 s at most.
workers_gone() {
  for _ in $(seq 1 300); do
    pgrep -f "worker --store $1" >/dev/null || return 0
    sleep 0.1
  done
  return 1
}
