// Plain C ABI over RelaxedExploration, for ctypes (src/translate/adversary/native_heuristics.py).
// Arrays are int32 and copied on creation; a handle is owned by the caller until destroyed.
#include "h2_reachability.h"
#include "relaxed_exploration.h"

#include <limits>
#include <new>

using adversary::RelaxedExploration;
using adversary::RelaxedTask;

#define ADV_API __attribute__((visibility("default")))

namespace {
std::vector<int> copy_ints(const int *data, int size) {
    return std::vector<int>(data, data + size);
}
}  // namespace

extern "C" {

/// Bumped whenever a signature below changes; the Python side refuses other versions.
ADV_API int adv_abi_version() { return 2; }

ADV_API void *adv_relaxed_create(int num_vars, const int *offsets, int num_facts, int num_actions,
                         const int *pre_start, const int *pre_facts, const int *eff_start,
                         const int *eff_facts, const int *cost, const int *op_of, int num_operators,
                         int num_goals, const int *goal) {
    try {
        RelaxedTask task;
        task.offsets = copy_ints(offsets, num_vars);
        task.num_facts = num_facts;
        task.pre_start = copy_ints(pre_start, num_actions + 1);
        task.pre_facts = copy_ints(pre_facts, pre_start[num_actions]);
        task.eff_start = copy_ints(eff_start, num_actions + 1);
        task.eff_facts = copy_ints(eff_facts, eff_start[num_actions]);
        task.cost = copy_ints(cost, num_actions);
        task.op_of = copy_ints(op_of, num_actions);
        task.num_operators = num_operators;
        task.goal = copy_ints(goal, num_goals);
        return new RelaxedExploration(std::move(task));
    } catch (...) {
        return nullptr;
    }
}

ADV_API void adv_relaxed_destroy(void *handle) { delete static_cast<RelaxedExploration *>(handle); }

ADV_API void adv_relaxed_set_alive(void *handle, const unsigned char *alive) {
    static_cast<RelaxedExploration *>(handle)->set_alive(alive);
}

ADV_API double adv_relaxed_h_add(void *handle, const int *state) {
    return static_cast<RelaxedExploration *>(handle)->h_add(state);
}

ADV_API double adv_relaxed_h_ff(void *handle, const int *state) {
    return static_cast<RelaxedExploration *>(handle)->h_ff(state);
}

ADV_API void *adv_h2_create(int num_facts, const int *var_of, int num_operators, const int *pre_start,
                            const int *pre_facts, const int *eff_start, const int *eff_facts, int num_vars,
                            const int *init, int num_goals, const int *goal) {
    try {
        auto *task = new adversary::H2Task;
        task->var_of = copy_ints(var_of, num_facts);
        task->pre_start = copy_ints(pre_start, num_operators + 1);
        task->pre_facts = copy_ints(pre_facts, pre_start[num_operators]);
        task->eff_start = copy_ints(eff_start, num_operators + 1);
        task->eff_facts = copy_ints(eff_facts, eff_start[num_operators]);
        task->init = copy_ints(init, num_vars);
        task->goal = copy_ints(goal, num_goals);
        return task;
    } catch (...) {
        return nullptr;
    }
}

ADV_API void adv_h2_destroy(void *handle) { delete static_cast<adversary::H2Task *>(handle); }

/// 1: the goal is h^2-unreachable with the alive operators (one byte each); 0: it is not; -1: no memory.
ADV_API int adv_h2_dead_end(void *handle, const unsigned char *alive) {
    try {
        return adversary::h2_dead_end(*static_cast<adversary::H2Task *>(handle), alive) ? 1 : 0;
    } catch (...) {
        return -1;
    }
}

}  // extern "C"
