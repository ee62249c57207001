"""One CleanRL-style update from an exported module's two losses, shared by export_test.sh's
continuous and discrete loops: each loss trains its own networks through its own optimizer,
both gradients taken at the same parameters (as metapg trains) before either step, and the
gradient routing checked on the way."""
import torch


def update_and_check_routing(loss_pi, loss_q, actor, qf1, q_optimizer, actor_optimizer):
    q_optimizer.zero_grad(set_to_none=True)
    actor_optimizer.zero_grad(set_to_none=True)
    loss_q.backward()
    assert all(p.grad is None or not p.grad.any() for p in actor.parameters()), \
        "loss_q trained the actor"
    assert all(p.grad is not None and p.grad.any() for p in qf1.parameters()), \
        "loss_q missed Q1"
    critic_grads = [p.grad.clone() for p in qf1.parameters()]
    loss_pi.backward()
    assert all(p.grad is not None and p.grad.any() for p in actor.parameters()), \
        "loss_pi missed the actor"
    assert all(torch.equal(g, p.grad) for g, p in zip(critic_grads, qf1.parameters())), \
        "loss_pi trained a critic"
    q_optimizer.step()
    actor_optimizer.step()
    assert torch.isfinite(loss_pi) and torch.isfinite(loss_q)
