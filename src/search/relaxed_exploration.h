// Relaxed exploration of a SAS task for the adversary's h_add and h_ff.
//
// Facts are integers (variable offset + value). Relaxed actions come from the Python side
// (heuristics.py builds them) in compressed rows, so both implementations explore the very same
// actions in the very same order. Tie-breaking, shared with the Python implementation:
//   * facts are settled in increasing (cost, fact index) order;
//   * a triggered action updates its effects in list order, and a fact's best supporter is the
//     first action that strictly lowers its cost.
// The values are therefore identical in C++ and Python, h_ff included.
#pragma once

#include <utility>
#include <vector>

namespace adversary {

/// The relaxed task: actions as compressed rows of precondition and effect facts.
struct RelaxedTask {
    std::vector<int> offsets;    // first fact of each variable
    int num_facts = 0;
    std::vector<int> pre_start;  // action a: pre_facts[pre_start[a] .. pre_start[a + 1])
    std::vector<int> pre_facts;
    std::vector<int> eff_start;  // action a: eff_facts[eff_start[a] .. eff_start[a + 1])
    std::vector<int> eff_facts;
    std::vector<int> cost;       // per action
    std::vector<int> op_of;      // the SAS operator of each action
    int num_operators = 0;
    std::vector<int> goal;       // goal facts
};

/// Dijkstra over facts with precondition counters, ignoring switched-off operators.
class RelaxedExploration {
public:
    explicit RelaxedExploration(RelaxedTask task);

    /// alive[op] != 0 when SAS operator op may be used (one byte per operator).
    void set_alive(const unsigned char *alive);
    /// Sum of the h_add costs of the goal facts; infinity when relaxed-unreachable.
    double h_add(const int *state);
    /// Total cost of the distinct operators of the best-supporter relaxed plan; infinity when
    /// relaxed-unreachable.
    double h_ff(const int *state);

private:
    bool explore(const int *state);

    RelaxedTask task_;
    int num_actions_;
    std::vector<int> pre_of_start_;  // fact f: actions with f as precondition, compressed rows
    std::vector<int> pre_of_;
    std::vector<int> free_;          // actions without preconditions
    std::vector<char> is_goal_;
    int distinct_goals_;
    std::vector<char> alive_;        // per operator

    // per-evaluation scratch
    std::vector<double> cost_;
    std::vector<int> supporter_;
    std::vector<char> done_;
    std::vector<int> remaining_;
    std::vector<int> pre_count_;
    std::vector<double> accumulated_;
    std::vector<std::pair<double, int>> heap_;
    std::vector<char> seen_;
    std::vector<char> chosen_;
    std::vector<char> op_counted_;
    std::vector<int> stack_;
    std::vector<int> touched_facts_, touched_actions_, touched_ops_;
};

}  // namespace adversary
