// h^2 reachability of a SAS task (Haslum & Geffner 2000, m = 2, costs ignored): which pairs of
// facts some state reachable from the initial state may hold together, over-approximated. A goal
// pair that is not reachable proves the task unsolvable, the question the adversary's exact search
// asks before letting an optimal search exhaust a state space (src/translate/adversary/relaxed/h2.py).
//
// Facts are integers (variable offset + value), operators compressed rows of precondition and
// effect facts; only unconditional effects (the Python side refuses tasks with conditional effects
// or axioms, where this reasoning would not be safe as written).
#pragma once

#include <vector>

namespace adversary {

struct H2Task {
    std::vector<int> var_of;     // fact -> its variable
    std::vector<int> pre_start;  // operator o: pre_facts[pre_start[o] .. pre_start[o + 1])
    std::vector<int> pre_facts;
    std::vector<int> eff_start;  // operator o: eff_facts[eff_start[o] .. eff_start[o + 1])
    std::vector<int> eff_facts;
    std::vector<int> init;       // one fact per variable
    std::vector<int> goal;
};

/// True when the goal is h^2-unreachable using only operators with alive[o] != 0.
bool h2_dead_end(const H2Task &task, const unsigned char *alive);

}  // namespace adversary
