#!/usr/bin/env bash
# End-to-end test of `metapg graph export`: SAC's exported losses drive a few steps of a
# CleanRL-style SAC update under Debian's python3-torch (the loop of docs/EXPORT.md), DQN's and
# discrete SAC's a CleanRL-style DQN update, and bad
# input fails as the other graph subcommands do. The numerics are held to the interpreter's
# in metapg/export/pytorch_export_test.cc.
set -u
metapg="$1"
here=$(cd "$(dirname "$0")" && pwd)
python=/usr/bin/python3  # Debian's, with python3-torch (scripts/install-deps)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

out=$("$metapg" graph export sac --format pytorch --out "$tmp/sac_loss.py") ||
  fail "export sac exited $?"
[ "$out" = "wrote $tmp/sac_loss.py" ] || fail "export printed '$out'"
grep -q '^    L_π = E\[log π(ã_t|s_t) − min(Q1(s_t, ã_t), Q2(s_t, ã_t))\]$' "$tmp/sac_loss.py" ||
  fail "the docstring lacks SAC's policy loss"
"$metapg" graph export sac | cmp -s - "$tmp/sac_loss.py" || fail "stdout differs from --out"

# A CleanRL-style loop: each loss trains its own networks through its own optimizer; both
# gradients are taken at the same parameters (as metapg trains) before either step.
"$python" - "$tmp" "$here/testdata" <<'PY' || fail "the CleanRL-style loop failed"
import copy, sys
import torch
sys.path[:0] = sys.argv[1:3]
import sac_loss
from export_update import update_and_check_routing

torch.manual_seed(0)
obs, act, batch_size = 3, 1, 32

class Actor(torch.nn.Module):  # states -> [batch, 2 * act]: loc, raw scale
    def __init__(self):
        super().__init__()
        self.net = torch.nn.Sequential(torch.nn.Linear(obs, 16), torch.nn.ReLU(),
                                       torch.nn.Linear(16, 2 * act))
    def forward(self, states):
        return self.net(states)

class Critic(torch.nn.Module):  # (states, actions) -> [batch, 1]
    def __init__(self):
        super().__init__()
        self.net = torch.nn.Sequential(torch.nn.Linear(obs + act, 16), torch.nn.ReLU(),
                                       torch.nn.Linear(16, 1))
    def forward(self, states, actions):
        return self.net(torch.cat([states, actions], -1))

actor, qf1, qf2 = Actor(), Critic(), Critic()
qf1_target, qf2_target = copy.deepcopy(qf1), copy.deepcopy(qf2)
q_optimizer = torch.optim.Adam(list(qf1.parameters()) + list(qf2.parameters()), lr=1e-3)
actor_optimizer = torch.optim.Adam(actor.parameters(), lr=1e-3)
target_before = [p.clone() for p in qf1_target.parameters()]
for step in range(5):
    data = {"states": torch.randn(batch_size, obs), "actions": torch.rand(batch_size, act) * 2 - 1,
            "rewards": torch.randn(batch_size), "next_states": torch.randn(batch_size, obs)}
    loss_pi, loss_q = sac_loss.losses(actor, qf1, qf2, qf1_target, qf2_target, data, 0.99)
    update_and_check_routing(loss_pi, loss_q, actor, qf1, q_optimizer, actor_optimizer)
    with torch.no_grad():  # Polyak averaging, outside the losses
        for p, tp in zip(qf1.parameters(), qf1_target.parameters()):
            tp.mul_(0.995).add_(0.005 * p)
assert all(p.grad is None for p in qf1_target.parameters()), "a target critic took a gradient"

# SB3's ReplayBufferSamples (rewards [batch, 1]) reads as the dict does, given the same noise.
import collections
Samples = collections.namedtuple(
    "ReplayBufferSamples", "observations actions next_observations dones rewards")
sb3 = Samples(data["states"], data["actions"], data["next_states"],
              torch.zeros(batch_size, 1), data["rewards"].reshape(-1, 1))
noise = [torch.randn(batch_size, act) for _ in range(sac_loss.NUM_SAMPLES)]
args = (actor, qf1, qf2, qf1_target, qf2_target)
from_dict = sac_loss.losses(*args, data, 0.99, noise=noise)
from_sb3 = sac_loss.losses(*args, sb3, 0.99, noise=noise)
assert all(torch.equal(x, y) for x, y in zip(from_dict, from_sb3)), "SB3 samples read differently"

# a policy may return (loc, scale) itself: the same head gives the same losses.
def loc_scale_policy(states):
    out = actor(states)
    return out[:, :act], (torch.nn.functional.softplus(out[:, act:].double()) + 1e-3).float()
from_pair = sac_loss.losses(loc_scale_policy, *args[1:], data, 0.99, noise=noise)
assert all(torch.allclose(x, y, rtol=1e-6) for x, y in zip(from_dict, from_pair)), \
    "a (loc, scale) policy reads differently"
assert any(not torch.equal(a, b) for a, b in zip(target_before, qf1_target.parameters()))
PY

# Discrete actions: the exported DQN and discrete SAC in a CleanRL-style DQN loop (logits
# and per-action Q heads on the state, actions as indices, SB3's dones), docs/EXPORT.md.
for g in dqn sac_discrete; do
  "$metapg" graph export $g --out "$tmp/${g}_loss.py" >/dev/null || fail "export $g exited $?"
done
grep -q '^    L_Q = E\[0.5·(r_t + (y1 − y1·d_t)·γ − Q1(s_t, a_t))²\]$' "$tmp/dqn_loss.py" ||
  fail "the docstring lacks DQN's critic loss"
"$python" - "$tmp" "$here/testdata" <<'PY' || fail "the discrete loop failed"
import collections, copy, sys
import torch
sys.path[:0] = sys.argv[1:3]
import dqn_loss, sac_discrete_loss
from export_update import update_and_check_routing

torch.manual_seed(0)
obs, n, batch_size = 4, 2, 32

def mlp(out):  # states -> [batch, out]
    return torch.nn.Sequential(torch.nn.Linear(obs, 16), torch.nn.ReLU(), torch.nn.Linear(16, out))

def batch_of(actions_dtype=torch.int64):
    return {"states": torch.randn(batch_size, obs), "next_states": torch.randn(batch_size, obs),
            "actions": torch.randint(0, n, (batch_size,)).to(actions_dtype),
            "rewards": torch.ones(batch_size), "dones": (torch.rand(batch_size) < 0.2).float()}

for module in (dqn_loss, sac_discrete_loss):
    actor, qf1, qf2 = mlp(n), mlp(n), mlp(n)
    qf1_target, qf2_target = copy.deepcopy(qf1), copy.deepcopy(qf2)
    q_optimizer = torch.optim.Adam(list(qf1.parameters()) + list(qf2.parameters()), lr=1e-3)
    actor_optimizer = torch.optim.Adam(actor.parameters(), lr=1e-3)
    for step in range(5):
        data = batch_of()
        loss_pi, loss_q = module.losses(actor, qf1, qf2, qf1_target, qf2_target, data, 0.99)
        update_and_check_routing(loss_pi, loss_q, actor, qf1, q_optimizer, actor_optimizer)
        if step % 2 == 1:  # a hard target copy, as CleanRL's DQN does
            qf1_target.load_state_dict(qf1.state_dict())
    assert all(p.grad is None for p in qf1_target.parameters()), "a target critic took a gradient"

    # SB3's ReplayBufferSamples (actions [batch, 1] int64, rewards and dones [batch, 1]) and a
    # dict of float indices read as the int64 dict does, given the same noise.
    Samples = collections.namedtuple(
        "ReplayBufferSamples", "observations actions next_observations dones rewards")
    sb3 = Samples(data["states"], data["actions"].reshape(-1, 1), data["next_states"],
                  data["dones"].reshape(-1, 1), data["rewards"].reshape(-1, 1))
    floats = dict(data, actions=data["actions"].float())
    noise = [torch.randn(batch_size) for _ in range(module.NUM_SAMPLES)]
    args = (actor, qf1, qf2, qf1_target, qf2_target)
    from_dict = module.losses(*args, data, 0.99, noise=noise)
    for other in (sb3, floats):
        assert all(torch.equal(x, y) for x, y in zip(from_dict, module.losses(*args, other, 0.99, noise=noise))), \
            "SB3 samples or float indices read differently"
    # the dones cut the bootstrap: all terminal differs from none terminal
    ends = module.losses(*args, dict(data, dones=torch.ones(batch_size)), 0.99, noise=noise)[1]
    goes_on = module.losses(*args, dict(data, dones=torch.zeros(batch_size)), 0.99, noise=noise)[1]
    assert not torch.equal(ends, goes_on), "dones do not reach the critic loss"
    try:
        module.losses(*args, dict(data, actions=data["actions"].float() + 0.5), 0.99)
        raise AssertionError("fractional actions were accepted")
    except ValueError as e:
        assert "action indices" in str(e), e
PY

# bad input: exit 2 naming the file, as the other graph subcommands
echo '{"format": "metapg-graph", "version": 9, "nodes": []}' >"$tmp/bad.json"
err=$("$metapg" graph export "$tmp/bad.json" --format pytorch 2>&1); rc=$?
[ $rc -eq 2 ] || fail "bad graph file: exit $rc, expected 2"
grep -q "bad.json: field 'version'" <<<"$err" || fail "bad graph file: message '$err'"
err=$("$metapg" graph export "$tmp/missing.json" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "missing graph file: exit $rc, expected 2"
grep -q "missing.json" <<<"$err" || fail "missing graph file: message '$err'"
err=$("$metapg" graph export sac --out "$tmp/no/such/dir/x.py" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "unwritable --out: exit $rc, expected 2"
grep -q "no/such/dir/x.py: cannot write" <<<"$err" || fail "unwritable --out: message '$err'"
"$metapg" graph export sac --format jax >/dev/null 2>&1 && fail "an unknown --format succeeded"
echo "export_test: ok"
