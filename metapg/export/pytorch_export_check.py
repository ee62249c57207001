"""Runs exported loss modules on the fixture metapg's export test wrote (pytorch_export_test.cc).

usage: python3 pytorch_export_check.py FIXTURE_DIR

FIXTURE_DIR/manifest.json lists the cases; each case names its exported module (a .py file
in FIXTURE_DIR) and holds the weights of tiny networks in metapg's flat layout, a batch, the
discount and the noise of every sample. The networks are ordinary torch.nn modules, as a
user's SAC loop would hold them. For each case this calls losses(...), back-propagates
loss_pi and loss_q separately (zeroing every gradient in between, as an optimizer loop
would) and records both losses and every network's gradient after each: the test checks
them against the interpreter and checks the routing (what each loss may train).
Writes FIXTURE_DIR/results.json.
"""

import importlib.util
import json
import os
import sys

import torch


class Mlp(torch.nn.Module):
    """metapg/nn/mlp.h: ReLU hidden layers, linear output; flat weights [in, out] row-major."""

    def __init__(self, dims, flat):
        super().__init__()
        self.layers = torch.nn.ModuleList()
        offset = 0
        for n_in, n_out in zip(dims[:-1], dims[1:]):
            layer = torch.nn.Linear(n_in, n_out)
            w = torch.tensor(flat[offset:offset + n_in * n_out], dtype=torch.float32)
            offset += n_in * n_out
            b = torch.tensor(flat[offset:offset + n_out], dtype=torch.float32)
            offset += n_out
            with torch.no_grad():
                layer.weight.copy_(w.reshape(n_in, n_out).t())
                layer.bias.copy_(b)
            self.layers.append(layer)
        assert offset == len(flat), "flat parameter count does not match the dims"

    def forward(self, x):
        for i, layer in enumerate(self.layers):
            x = layer(x)
            if i + 1 < len(self.layers):
                x = torch.relu(x)
        return x

    def flat_grad(self):
        """The gradient in metapg's flat layout, or None if no gradient reached it."""
        if all(layer.weight.grad is None and layer.bias.grad is None for layer in self.layers):
            return None
        parts = []
        for layer in self.layers:
            for p, g in ((layer.weight, layer.weight.grad), (layer.bias, layer.bias.grad)):
                g = torch.zeros_like(p) if g is None else g
                parts.append((g.t() if g.dim() == 2 else g).reshape(-1))
        return torch.cat(parts).tolist()


class Critic(Mlp):
    """q(states, actions) -> [batch, 1] on concat(state, action), as the interpreter's critic."""

    def forward(self, states, actions):
        return super().forward(torch.cat([states, actions], -1))


class DiscreteCritic(Mlp):
    """q(states) -> [batch, n], a value per action (the interpreter's discrete critic)."""

    def forward(self, states):
        return super().forward(states)


def load_module(path):
    spec = importlib.util.spec_from_file_location(os.path.basename(path)[:-3], path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def tensor(values, shape):
    return torch.tensor(values, dtype=torch.float32).reshape(shape)


def run_case(directory, case):
    exported = load_module(os.path.join(directory, case["module"]))
    obs, act, batch_size = case["obs"], case["action"], case["batch"]
    hidden = case["hidden"]
    critic_names = ("q1", "q2", "q1_target", "q2_target")
    if case["discrete"]:  # act is the number of actions: n logits, n values, an index per row
        policy = Mlp([obs] + hidden + [act], case["policy"])
        critics = {name: DiscreteCritic([obs] + hidden + [act], case[name])
                   for name in critic_names}
        # as Stable-Baselines3 stores them: [batch, 1] int64
        actions = torch.tensor(case["actions"], dtype=torch.int64).reshape(batch_size, 1)
        noise_shape = (batch_size,)
    else:
        policy = Mlp([obs] + hidden + [2 * act], case["policy"])
        critics = {name: Critic([obs + act] + hidden + [1], case[name]) for name in critic_names}
        actions = tensor(case["actions"], (batch_size, act))
        noise_shape = (batch_size, act)
    networks = {"policy": policy, **critics}
    batch = {
        "states": tensor(case["states"], (batch_size, obs)),
        "next_states": tensor(case["next_states"], (batch_size, obs)),
        "actions": actions,
        "rewards": tensor(case["rewards"], (batch_size,)),
    }
    if "dones" in case:  # the module reads done_t
        batch["dones"] = tensor(case["dones"], (batch_size, 1))
    noise = [tensor(n, noise_shape) for n in case["noise"]]
    assert exported.NUM_SAMPLES == len(noise), "the module and the interpreter count samples apart"

    loss_pi, loss_q = exported.losses(policy, critics["q1"], critics["q2"], critics["q1_target"],
                                      critics["q2_target"], batch, case["gamma"], noise=noise)
    result = {"loss_pi": loss_pi.item(), "loss_q": loss_q.item()}
    for label, loss in (("grad_pi", loss_pi), ("grad_q", loss_q)):
        for net in networks.values():
            net.zero_grad(set_to_none=True)
        loss.backward()
        result[label] = {name: net.flat_grad() for name, net in networks.items()}
    return result


def main():
    directory = sys.argv[1]
    with open(os.path.join(directory, "manifest.json")) as f:
        cases = json.load(f)["cases"]
    torch.set_num_threads(1)
    results = {}
    for case in cases:
        results[case["name"]] = run_case(directory, case)
    with open(os.path.join(directory, "results.json"), "w") as f:
        json.dump({"torch": torch.__version__, "results": results}, f)


if __name__ == "__main__":
    main()
