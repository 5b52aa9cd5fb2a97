#include "h2_reachability.h"

#include <algorithm>

namespace adversary {

namespace {
/// Symmetric pair table; pair (f, f) says the fact itself is reachable.
class Pairs {
public:
    explicit Pairs(int facts) : facts_(facts), bits_(static_cast<size_t>(facts) * facts, 0) {}
    bool get(int a, int b) const { return bits_[static_cast<size_t>(a) * facts_ + b]; }
    /// Set (a, b); true when it was new.
    bool set(int a, int b) {
        char &cell = bits_[static_cast<size_t>(a) * facts_ + b];
        if (cell)
            return false;
        cell = 1;
        bits_[static_cast<size_t>(b) * facts_ + a] = 1;
        return true;
    }

private:
    int facts_;
    std::vector<char> bits_;
};
}  // namespace

bool h2_dead_end(const H2Task &task, const unsigned char *alive) {
    const int facts = static_cast<int>(task.var_of.size());
    const int operators = static_cast<int>(task.pre_start.size()) - 1;
    Pairs reached(facts);
    for (int a : task.init)
        for (int b : task.init)
            reached.set(a, b);
    std::vector<char> touches(static_cast<size_t>(facts), 0);  // scratch: fact's variable is an effect's
    std::vector<char> done(static_cast<size_t>(operators), 0);  // effect pairs added once
    bool changed = true;
    while (changed) {
        changed = false;
        for (int o = 0; o < operators; ++o) {
            if (!alive[o])
                continue;
            const int *pre = task.pre_facts.data() + task.pre_start[o];
            const int *pre_end = task.pre_facts.data() + task.pre_start[o + 1];
            bool applicable = true;
            for (const int *p = pre; p != pre_end && applicable; ++p)
                for (const int *q = p; q != pre_end && applicable; ++q)
                    applicable = reached.get(*p, *q);
            if (!applicable)
                continue;
            const int *eff = task.eff_facts.data() + task.eff_start[o];
            const int *eff_end = task.eff_facts.data() + task.eff_start[o + 1];
            if (!done[o]) {
                done[o] = 1;
                for (const int *e = eff; e != eff_end; ++e)
                    for (const int *f = e; f != eff_end; ++f)
                        changed |= reached.set(*e, *f);
            }
            // A fact g the operator leaves alone stays true beside its effects, if g can hold with
            // the whole precondition.
            for (const int *e = eff; e != eff_end; ++e)
                touches[task.var_of[*e]] = 1;
            for (int g = 0; g < facts; ++g) {
                if (touches[task.var_of[g]] || !reached.get(g, g))
                    continue;
                bool with_pre = true;
                for (const int *p = pre; p != pre_end && with_pre; ++p)
                    with_pre = reached.get(g, *p);
                if (!with_pre)
                    continue;
                for (const int *e = eff; e != eff_end; ++e)
                    changed |= reached.set(g, *e);
            }
            for (const int *e = eff; e != eff_end; ++e)
                touches[task.var_of[*e]] = 0;
        }
    }
    for (size_t i = 0; i < task.goal.size(); ++i)
        for (size_t j = i; j < task.goal.size(); ++j)
            if (!reached.get(task.goal[i], task.goal[j]))
                return true;
    return false;
}

}  // namespace adversary
