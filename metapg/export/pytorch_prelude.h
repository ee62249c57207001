#pragma once

// The fixed Python text of an exported module (metapg/export/pytorch_export.h): the
// `losses` entry point and the helpers that write each op in its kernel's numerically safe
// form. Kept apart from the generator so that the generator reads as C++ and this as Python.

#include <string_view>

namespace metapg::pytorch_text {

// After the docstring: imports, NUM_SAMPLES is appended by the generator.
inline constexpr std::string_view kImports = R"PY(
import contextlib
import math

import torch
import torch.nn.functional as F

)PY";

// The entry point. Both loss functions take the same arguments, in this order; the markers
// {dones_doc}, {dones_field} and {dones_arg} are empty unless the graph reads done_t
// (kDones* below), so a graph of the paper's tasks exports as it always did. The action
// space fills {networks_doc}, {actions_doc}, {noise_doc} and {actions_field} (kContinuous*
// and kDiscrete* below).
inline constexpr std::string_view kEntryPoint = R"PY(

def losses(policy, q1, q2, q1_target, q2_target, batch, gamma, noise=None, generator=None):
    """Returns (loss_pi, loss_q), two scalar tensors (the equations are the module's docstring).

    loss_pi.backward() reaches the policy's parameters only: the critics are evaluated with
    their parameters frozen (gradients still flow through their inputs into sampled
    actions). loss_q.backward() reaches the parameters of q1 and q2 only: the policy is
    evaluated frozen. The target critics never receive a gradient. A loss that does not
    depend on the networks it trains still back-propagates, as zero gradients. Both losses
    read the same noise (each is evaluated on its own graph, so the forward pass of a node
    both use runs twice).

{networks_doc}
        All five are torch.nn.Modules for the routing above (a plain function's parameters
        cannot be frozen), the targets modules of their own.
    batch: a mapping with "states", "actions", "rewards", "next_states", or an object with
        Stable-Baselines3's names (observations, actions, rewards, next_observations).
        Rewards [batch] or [batch, 1], already multiplied by any reward scale.{actions_doc}{dones_doc}
    gamma: the discount, a float or a 0-dim tensor.
{noise_doc}
    """
    s_t, s_tp1, a_t, r_t = _batch_fields(batch){actions_field}{dones_field}
    gamma = torch.as_tensor(gamma, dtype=s_t.dtype, device=s_t.device)
    eps = _Noise(noise, generator)
    with _frozen(q1, q2, q1_target, q2_target):
        loss_pi = _policy_loss(policy, q1, q2, q1_target, q2_target, s_t, s_tp1, a_t, r_t, gamma, eps{dones_arg})
    with _frozen(policy, q1_target, q2_target):
        loss_q = _critic_loss(policy, q1, q2, q1_target, q2_target, s_t, s_tp1, a_t, r_t, gamma, eps{dones_arg})
    return _trainable(loss_pi, policy), _trainable(loss_q, q1, q2)
)PY";

// What {dones_doc}, {dones_field} and {dones_arg} of kEntryPoint become for a graph that
// reads done_t.
inline constexpr std::string_view kDonesDoc = R"PY(
        "dones" (Stable-Baselines3's dones) [batch] or [batch, 1]: 1 where next_state is
        terminal, 0 otherwise; a time limit (truncation) is not terminal.)PY";
inline constexpr std::string_view kDonesField = R"PY(
    done_t = _batch_dones(batch, s_t))PY";
inline constexpr std::string_view kDonesArg = ", done_t";

// The markers of kEntryPoint and kPlumbing that follow the action space. Continuous: ACME's
// tanh-Gaussian and critics of (state, action), exactly the text of before discrete actions.
inline constexpr std::string_view kContinuousNetworksDoc =
    R"PY(    policy(states) -> [batch, 2 * action_dim]: columns [0, A) the Gaussian's loc, [A, 2A)
        its raw scale (scale = softplus(raw) + 1e-3); or a pair (loc, scale) [batch, A] each.
        The distribution is ACME's tanh-squashed Gaussian.
    q1, q2, q1_target, q2_target: q(states, actions) -> [batch] or [batch, 1].)PY";
inline constexpr std::string_view kContinuousNoiseDoc =
    R"PY(    noise: optional list of NUM_SAMPLES tensors [batch, A], the epsilon ~ N(0, 1) of each
        reparameterized sample in order; drawn with torch.randn(generator=generator) if None.)PY";
inline constexpr std::string_view kContinuousNoiseLike = "dist[0]";

// Discrete: a categorical policy over n logits, critics with one value per action (a DQN
// head), actions as indices.
inline constexpr std::string_view kDiscreteNetworksDoc =
    R"PY(    policy(states) -> [batch, n]: the logits of the n actions; the distribution is
        Categorical(softmax(logits)).
    q1, q2, q1_target, q2_target: q(states) -> [batch, n], each action's value (a DQN head).)PY";
inline constexpr std::string_view kDiscreteActionsDoc = R"PY(
        Actions [batch] or [batch, 1] action indices in [0, n): integers, or floats holding
        whole numbers (Stable-Baselines3 stores them as [batch, 1]).)PY";
inline constexpr std::string_view kDiscreteNoiseDoc =
    R"PY(    noise: optional list of NUM_SAMPLES tensors [batch], the epsilon ~ N(0, 1) of each
        sampled action in order (the action is the index at the uniform Phi(epsilon)); drawn
        with torch.randn(generator=generator) if None.)PY";
inline constexpr std::string_view kDiscreteActionsField = R"PY(
    a_t = _action_indices(a_t))PY";
inline constexpr std::string_view kDiscreteNoiseLike = "dist[..., 0]";

// Emitted for a graph for discrete actions.
inline constexpr std::string_view kActionIndices = R"PY(

def _action_indices(actions):
    """The batch's actions as int64 indices [batch]; floats must hold whole numbers."""
    actions = torch.as_tensor(actions).reshape(-1)
    if actions.is_floating_point():
        if not torch.equal(actions, torch.round(actions)):
            raise ValueError("batch actions: expected action indices (whole numbers)")
        actions = actions.long()
    return actions
)PY";

// Emitted for a graph that reads done_t.
inline constexpr std::string_view kBatchDones = R"PY(

def _batch_dones(batch, like):
    """The batch's terminal flags as [batch], in the states' dtype."""
    dones = batch["dones"] if isinstance(batch, dict) else batch.dones
    return torch.as_tensor(dones, device=like.device).reshape(-1).to(like.dtype)
)PY";

// Always emitted: the plumbing of `losses`. {noise_like} is a tensor of the shape of one
// sample's noise, read from its distribution (kContinuousNoiseLike, kDiscreteNoiseLike).
inline constexpr std::string_view kPlumbing = R"PY(

# ---- plumbing ----------------------------------------------------------------------------


def _batch_fields(batch):
    def field(name, sb3_name):
        if isinstance(batch, dict):
            return batch[name] if name in batch else batch[sb3_name]
        return getattr(batch, name) if hasattr(batch, name) else getattr(batch, sb3_name)

    states = field("states", "observations")
    next_states = field("next_states", "next_observations")
    actions = field("actions", "actions")
    rewards = field("rewards", "rewards").reshape(-1)
    return states, next_states, actions, rewards


class _Noise:
    """The epsilon of sample k: the caller's noise[k], or one draw shared by both losses."""

    def __init__(self, noise, generator):
        self._given = noise
        self._generator = generator
        self._drawn = {}

    def __call__(self, k, dist):
        if self._given is not None:
            return self._given[k]
        if k not in self._drawn:
            like = {noise_like}
            self._drawn[k] = torch.randn(
                like.shape, generator=self._generator, dtype=like.dtype, device=like.device)
        return self._drawn[k]


@contextlib.contextmanager
def _frozen(*networks):
    """Evaluates `networks` as constants: their parameters take no gradient, inputs still do."""
    params = [p for net in networks if isinstance(net, torch.nn.Module)
              for p in net.parameters() if p.requires_grad]
    for p in params:
        p.requires_grad_(False)
    try:
        yield
    finally:
        for p in params:
            p.requires_grad_(True)


def _trainable(loss, *networks):
    """A loss that reaches none of the parameters it trains back-propagates zeros."""
    if loss.requires_grad:
        return loss
    zeros = [p.reshape(-1)[:0].sum() for net in networks if isinstance(net, torch.nn.Module)
             for p in net.parameters()]
    return loss + sum(zeros) if zeros else loss
)PY";

// One helper per op that is not a plain torch expression, emitted when a graph uses it.
inline constexpr std::string_view kActionDist = R"PY(

def _action_dist(policy, states):
    """pi(.|s): (loc, scale) of the Gaussian before tanh; scale = softplus(raw) + 1e-3."""
    out = policy(states)
    if isinstance(out, (tuple, list)):
        return out[0], out[1]
    a = out.shape[-1] // 2
    scale = F.softplus(out[..., a:].double()) + 1e-3  # in double, as metapg/nn/tanh_gaussian.cc
    return out[..., :a], scale.to(out.dtype)
)PY";

inline constexpr std::string_view kQValue = R"PY(

def _q_value(q, states, actions):
    """Q(s, a) as [batch]."""
    return q(states, actions).reshape(-1)
)PY";

inline constexpr std::string_view kSample = R"PY(

def _sample(dist, eps):
    """Reparameterized tanh(loc + scale * eps), in double and rounded once."""
    loc, scale = dist
    return torch.tanh(loc.double() + scale.double() * eps.double()).to(loc.dtype)
)PY";

inline constexpr std::string_view kLogProb = R"PY(

# ACME's clip of log_prob, from the float32 threshold 0.999: c = float32(0.999),
# atanh(c), and log(1 - c).
_CLIP = 0.9990000128746033
_ATANH_CLIP = 3.800207607813536
_LOG_TAIL_WIDTH = -6.907768153668287
_HALF_LOG_2PI = 0.91893853320467274178


def _log_ndtr(w):
    """log Phi(w), the standard normal log-CDF, stable for every finite w (in double)."""
    high = torch.clamp(w, min=5.0)
    mid = torch.clamp(w, min=-30.0, max=5.0)
    low = torch.clamp(w, max=-30.0)
    r = 1.0 / (low * low)
    series = 1.0 + r * (-1.0 + r * (3.0 + r * (-15.0 + r * 105.0)))
    return torch.where(
        w > 5.0, torch.log1p(-0.5 * torch.erfc(high * math.sqrt(0.5))),
        torch.where(w > -30.0, torch.log(0.5 * torch.erfc(-mid * math.sqrt(0.5))),
                    -0.5 * low * low - torch.log(-low) - _HALF_LOG_2PI + torch.log(series)))


def _log_prob(dist, action):
    """log pi(a|s) of the tanh-squashed Gaussian, summed over action dims (in double).

    Inside |a| < 0.999 the Normal log-density of atanh(a) minus the tanh log-det-Jacobian;
    at |a| >= 0.999 the average density of the tail mass beyond the clip (ACME), so the
    action's gradient there is 0 and the value is finite even for |a| >= 1.
    """
    loc, scale = dist[0].double(), dist[1].double()
    a = action.double()
    left, right = a <= -_CLIP, a >= _CLIP
    u = torch.atanh(torch.clamp(a, -_CLIP, _CLIP))
    z = (u - loc) / scale
    log_det = 2.0 * (math.log(2.0) - u - F.softplus(-2.0 * u))
    inside = -0.5 * z * z - torch.log(scale) - _HALF_LOG_2PI - log_det
    zero = torch.zeros_like(loc)
    tail_left = _log_ndtr(torch.where(left, (-_ATANH_CLIP - loc) / scale, zero)) - _LOG_TAIL_WIDTH
    tail_right = _log_ndtr(torch.where(right, (loc - _ATANH_CLIP) / scale, zero)) - _LOG_TAIL_WIDTH
    per_dim = torch.where(left, tail_left, torch.where(right, tail_right, inside))
    return per_dim.sum(-1).to(action.dtype)
)PY";

inline constexpr std::string_view kDiv = R"PY(

def _div(x, y):
    """x / (y + copysign(1e-6, y)): the denominator's magnitude is at least 1e-6."""
    return x / (y + torch.copysign(torch.full_like(y, 1e-6), y))
)PY";

inline constexpr std::string_view kLog = R"PY(

def _log(x):
    """log(|x| + 1e-8): finite for every finite x."""
    return torch.log(torch.abs(x) + 1e-8)
)PY";

inline constexpr std::string_view kStd = R"PY(

def _std(x):
    """Population std over the last axis, sqrt(var + 1e-8)."""
    centred = x - x.mean(-1, keepdim=True)
    return torch.sqrt((centred * centred).mean(-1) + 1e-8)
)PY";

inline constexpr std::string_view kMinMaxLast = R"PY(

def _min_last(x):
    """Minimum over the last axis; the gradient goes to the first minimum."""
    return torch.gather(x, -1, torch.argmin(x, -1, keepdim=True)).squeeze(-1)


def _max_last(x):
    """Maximum over the last axis; the gradient goes to the first maximum."""
    return torch.gather(x, -1, torch.argmax(x, -1, keepdim=True)).squeeze(-1)
)PY";

inline constexpr std::string_view kMinMax2 = R"PY(

def _min2(x, y):
    """Element-wise minimum; a tie sends half the gradient to each side."""
    return torch.where(x == y, 0.5 * x + 0.5 * y, torch.minimum(x, y))


def _max2(x, y):
    """Element-wise maximum; a tie sends half the gradient to each side."""
    return torch.where(x == y, 0.5 * x + 0.5 * y, torch.maximum(x, y))
)PY";

inline constexpr std::string_view kClamp = R"PY(

def _clamp(x):
    """Clamp to [-1, 1]; gradient 1 strictly inside, 0 outside and on the bounds."""
    return torch.where((x > -1.0) & (x < 1.0), x, torch.clamp(x, -1.0, 1.0).detach())
)PY";

inline constexpr std::string_view kDiscountedCumsum = R"PY(

def _discounted_cumsum(x, d):
    """Reverse discounted sum along the last axis: y_i = x_i + d * y_(i+1)."""
    acc = torch.zeros_like(x[..., 0])
    out = []
    for i in reversed(range(x.shape[-1])):
        acc = x[..., i] + d * acc
        out.append(acc)
    return torch.stack(out[::-1], -1)
)PY";

// The discrete forms of the ops whose numbers follow the action space (the continuous ones
// above), as metapg/loss/discrete_kernels.cc computes them: a distribution is log pi(.|s)
// [batch, n] and an action an int64 index [batch].
inline constexpr std::string_view kCategoricalActionDist = R"PY(

def _action_dist(policy, states):
    """pi(.|s) as log pi(.|s) [batch, n]: the log-softmax of the logits, in double."""
    logits = policy(states)
    return torch.log_softmax(logits.double(), -1).to(logits.dtype)
)PY";

inline constexpr std::string_view kCategoricalQValue = R"PY(

def _q_value(q, states, actions):
    """Q(s, a) [batch]: the critic's value of each row's action."""
    return torch.gather(q(states), -1, actions.unsqueeze(-1)).squeeze(-1)
)PY";

inline constexpr std::string_view kCategoricalQValues = R"PY(

def _q_values(q, states):
    """Q(s, .) [batch, n]: the critic's value of every action."""
    values = q(states)
    if values.dim() != 2:
        raise ValueError(f"q(states): expected [batch, n] values, got {list(values.shape)}")
    return values
)PY";

inline constexpr std::string_view kCategoricalSample = R"PY(

def _sample(log_pi, eps):
    """The action index at the uniform u = Phi(eps) (below 1 - 1e-7, rounded to float32): the
    smallest j with pi_0 + ... + pi_j > u * (pi_0 + ... + pi_(n-1)), else the last, in double.
    A discrete draw passes no gradient back."""
    with torch.no_grad():
        u = torch.clamp(0.5 * torch.erfc(-eps.double() / math.sqrt(2.0)), max=1.0 - 1e-7)
        u = u.to(torch.float32).double()
        probs = torch.exp(log_pi.double())
        below = torch.cumsum(probs[..., :-1], -1) <= (u * probs.sum(-1)).unsqueeze(-1)
        return below.sum(-1)
)PY";

inline constexpr std::string_view kCategoricalLogProb = R"PY(

def _log_prob(log_pi, actions):
    """log pi(a|s) [batch] of each row's action."""
    return torch.gather(log_pi, -1, actions.unsqueeze(-1)).squeeze(-1)
)PY";

}  // namespace metapg::pytorch_text
