"""The dense disjunctive search, compiled whole with numba.

The CDCL-style search of :mod:`stratgraph_cli.temporal.solver` (DPLL(T) over disjunct
atoms, difference logic; the sparse fallback there is the same search in Python): every
step — assignment, nogood watching, forward checking, unit propagation, first-UIP
analysis, backjumping, LBD forgetting, Luby restarts, activity decisions — runs as
machine code on flat arrays:

- the STP is a stack of shortest-path matrices ``d[state, u, v]`` (seconds: bound on
  x_v − x_u) with provenance ``via`` (the state whose edge last shortened an entry);
- literal 2g asserts disjunct g, 2g + 1 its negation; atom states UNKNOWN, TRUE,
  NEGATED, REFUTED (ruled out by the matrix: forward checking);
- nogoods are a flat literal pool (``ng_start``/``ng_len``) watched by two literals
  through linked lists (node 2·ng + j watches position j of nogood ng);
- the reason of a literal is (kind, a, b): 0 none; 1 unit of constraint a (computed on
  demand from the matrices); 2 the segment (a, b) of ``rpool``; 3 nogood a without the
  literal's negation;
- constraint masks (which constraints a derivation used: the unsatisfiable core) are
  bit sets of 64-bit words.

The arrays travel in tuples (P problem, T theory, A atoms, L literals, R trail, N
nogoods, B scratch; see :func:`run`). The functions on the hot path are compiled
without numba's reference counting (``_nrt=False``: they allocate nothing and only
borrow arrays the caller keeps alive); with it, atomic reference-count updates on
every array taken from a tuple cost two thirds of the time; only :func:`run`, which
allocates the scratch, counts references. Small helpers are inlined
(``inline='always'``); the others are called, which keeps the first compilation
(≈ 16 s CPU, once per machine: ``cache=True``) short.

:func:`run` advances the search by at most ``budget`` conflicts + decisions and returns
to Python (which enforces the timeout) at a decision point; it also returns before
learning when the nogood arrays are full, or before a decision when the reason pool
might be (Python enlarges them and calls again, the search resumes where it stopped). The caller owns every array
(:class:`stratgraph_cli.temporal.solver._DenseSearch`); ``sc`` holds the scalar state
(indices below), ``fs[0]`` the activity bump.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from stratgraph_cli.temporal.kernels import insert_edge, path_tags_into

#: Conflicts before the first restart; later restarts follow the Luby sequence.
RESTART_BASE = 64
#: Conflicts before the first forgetting of the worse half of the learned nogoods,
#: and the growth of that interval per forgetting.
REDUCE_FIRST = 2000
REDUCE_GROWTH = 300
#: Growth of the activity bump per conflict (VSIDS-style decay of older conflicts).
ACTIVITY_GROWTH = 1.1

UNKNOWN, TRUE, NEGATED, REFUTED = 0, 1, 2, 3  # atom states

# results of run()
CONTINUE, CONSISTENT, INCONSISTENT, GROW = 0, 1, 2, 3
# modes (sc[MODE])
FRESH, NORMAL, LEARN = 0, 1, 2

# indices into sc
(TRAIL_LEN, STP_STATE, UNDO_LEN, LEVEL, POOL_LEN, CONFLICTS, DECISIONS, RESTARTS, NEXT_RESTART,
 NEXT_REDUCE, REDUCTIONS, N_NG, NG_POOL, N_LEARNED, MODE, LEARN_LEN, BACK, ROOT_DONE, CONF_LEN,
 SC_SIZE) = range(20)


def luby_term(i: int) -> int:
    """The i-th term (1-based) of the Luby sequence 1 1 2 1 1 2 4 …"""
    k = 1
    while (1 << k) - 1 < i:
        k += 1
    while True:
        if i == (1 << k) - 1:
            return 1 << (k - 1)
        i -= (1 << (k - 1)) - 1
        k = 1
        while (1 << k) - 1 < i:
            k += 1


luby = njit(cache=True)(luby_term)


@njit(cache=True, inline='always')
def new_stamp(P, T, A, L, R, N, B):
    """A fresh mark value (a scratch mark array holds the set of entries equal to it)."""
    stamps = B[19]
    stamps[0] += 1
    return stamps[0]


@njit(cache=True, inline='always')
def tags_into(P, T, A, L, R, N, B, u, v, state, out, mark, stamp, n, skip):
    """Append (each once) the tags ≠ ``skip`` of the inserted edges on a shortest u → v
    path in ``state``; the new length."""
    return path_tags_into(T[1], T[2], T[3], T[4], u, v, state, out, mark, stamp, n, skip, B[18])


@njit(cache=True, inline='always')
def falsity_into(P, T, A, L, R, N, B, g, out, mark, stamp, n):
    """Append the trail literals that make disjunct g false."""
    source, target, hi = P[0], P[1], P[3]
    d = T[0]
    st, refuted_at = A[0], A[7]
    if st[g] == NEGATED:
        x = 2 * g + 1
        if mark[x] != stamp:
            mark[x] = stamp
            out[n] = x
            n += 1
        return n
    state = refuted_at[g]
    s = source[g]
    t = target[g]
    if hi[g] + d[state, t, s] < 0:  # refuted by the path t → s (x_t − x_s ≥ −D[t, s] > hi) …
        s, t = t, s
    return tags_into(P, T, A, L, R, N, B, s, t, state, out, mark, stamp, n, -1)  # … or by s → t


@njit(cache=True, _nrt=False)
def reason_into(P, T, A, L, R, N, B, lit, out, mark):
    """The literals that implied ``lit``, into ``out``; their number."""
    starts = P[5]
    reason_kind, reason_a, reason_b = L[1], L[2], L[3]
    rpool = R[6]
    ng_lits, ng_start, ng_len = N[0], N[1], N[2]
    kind = reason_kind[lit]
    if kind == 0:
        return 0
    stamp = new_stamp(P, T, A, L, R, N, B)
    n = 0
    if kind == 1:
        k = reason_a[lit]
        g = lit >> 1
        for x in range(starts[k], starts[k + 1]):
            if x != g:
                n = falsity_into(P, T, A, L, R, N, B, x, out, mark, stamp, n)
    elif kind == 2:
        for i in range(reason_b[lit]):
            out[n] = rpool[reason_a[lit] + i]
            n += 1
    else:
        ng = reason_a[lit]
        neg = lit ^ 1
        base = ng_start[ng]
        for i in range(ng_len[ng]):
            x = ng_lits[base + i]
            if x != neg:
                out[n] = x
                n += 1
    return n


@njit(cache=True, inline='always')
def set_mask(P, T, A, L, R, N, B, row, mkind, marg):
    """row := the constraint mask (none / bit marg / nogood marg's)."""
    ng_mask = N[3]
    n_w = L[4].shape[1]
    one = np.uint64(1)
    zero = np.uint64(0)
    for w in range(n_w):
        row[w] = zero
    if mkind == 1:
        row[marg >> 6] |= one << np.uint64(marg & 63)
    elif mkind == 2:
        for w in range(n_w):
            row[w] = ng_mask[marg, w]


@njit(cache=True, inline='always')
def conf_add(P, T, A, L, R, N, B, x, stamp):

    conf_buf, conf_mark, sc = B[5], B[6], B[22]
    if conf_mark[x] != stamp:
        conf_mark[x] = stamp
        conf_buf[sc[CONF_LEN]] = x
        sc[CONF_LEN] += 1


@njit(cache=True, _nrt=False)
def root_into(P, T, A, L, R, N, B, lit, row):
    """row |= the constraint mask of the whole derivation of a root-level literal
    (root masks are filled in trail order: reasons precede what they imply)."""
    kmask, root_mask = L[4], L[5]
    trail, ls_trail = R[0], R[2]
    rbuf2, rmark2, sc = B[10], B[11], B[22]
    n_w = L[4].shape[1]
    end = sc[TRAIL_LEN] if sc[LEVEL] == 0 else ls_trail[0]
    while sc[ROOT_DONE] < end:
        x = trail[sc[ROOT_DONE]]
        for w in range(n_w):
            root_mask[x, w] = kmask[x, w]
        n = reason_into(P, T, A, L, R, N, B, x, rbuf2, rmark2)
        for i in range(n):
            y = rbuf2[i]
            for w in range(n_w):
                root_mask[x, w] |= root_mask[y, w]
        sc[ROOT_DONE] += 1
    for w in range(n_w):
        row[w] |= root_mask[lit, w]


@njit(cache=True, inline='always')
def insert(P, T, A, L, R, N, B, lit, stamp):
    """Add a literal's edges to the STP: 0, or 1 with (nothing added) the other
    literals closing a negative cycle with them put into the conflict."""
    lit_ne, lit_u, lit_v, lit_w = P[6], P[7], P[8], P[9]
    d, via, edge_u, edge_v, edge_tag = T[0], T[1], T[2], T[3], T[4]
    conf_buf, conf_mark, sc = B[5], B[6], B[22]
    mark = sc[STP_STATE]
    for e in range(lit_ne[lit]):
        u = lit_u[lit, e]
        v = lit_v[lit, e]
        w = lit_w[lit, e]
        s = sc[STP_STATE]
        if d[s, u, v] <= w:
            continue
        if d[s, v, u] + w < 0:
            sc[CONF_LEN] = tags_into(P, T, A, L, R, N, B, v, u, s, conf_buf, conf_mark, stamp, 0, lit)
            sc[STP_STATE] = mark
            return 1
        insert_edge(d, via, s, u, v, w, True)
        edge_u[s + 1] = u
        edge_v[s + 1] = v
        edge_tag[s + 1] = lit
        sc[STP_STATE] = s + 1
    return 0


@njit(cache=True, inline='always')
def watch(P, T, A, L, R, N, B, lit):
    """Visit the nogoods watching a literal that just became true: move their watch
    or queue the implication of their last open literal's negation."""
    st = A[0]
    watch_head = L[6]
    ng_lits, ng_start, ng_len, ng_deleted, wnext = N[0], N[1], N[2], N[4], N[5]
    imp_lit, imp_ng, imp_top = B[2], B[3], B[4]
    prev = -1
    node = watch_head[lit]
    while node >= 0:
        nxt = wnext[node]
        ng = node >> 1
        j = node & 1
        if ng_deleted[ng]:
            if prev < 0:
                watch_head[lit] = nxt
            else:
                wnext[prev] = nxt
            node = nxt
            continue
        base = ng_start[ng]
        other = ng_lits[base + 1 - j]
        so = st[other >> 1]
        if (so == TRUE) if other & 1 else (so >= NEGATED):  # other is false: satisfied
            prev = node
            node = nxt
            continue
        moved = False
        for i in range(base + 2, base + ng_len[ng]):
            x = ng_lits[i]
            if st[x >> 1] != (NEGATED if x & 1 else TRUE):
                ng_lits[i] = lit
                ng_lits[base + j] = x
                if prev < 0:
                    watch_head[lit] = nxt
                else:
                    wnext[prev] = nxt
                wnext[node] = watch_head[x]
                watch_head[x] = node
                moved = True
                break
        if not moved:
            prev = node
            imp_lit[imp_top[0]] = other ^ 1
            imp_ng[imp_top[0]] = ng
            imp_top[0] += 1
        node = nxt


@njit(cache=True, _nrt=False)
def assign(P, T, A, L, R, N, B, lit, rkind, ra, rb, mkind, marg):
    """Put a literal on the trail; 1 on a conflict (then in ``conf_buf``/``conf_mask``)."""
    owner = P[4]
    st, unknown, nsat, nfalse, sat, phase = A[0], A[1], A[2], A[3], A[4], A[6]
    level_of, reason_kind, reason_a, reason_b, kmask = L[0], L[1], L[2], L[3], L[4]
    trail, undo_log = R[0], R[1]
    queue, qp, conf_mask, rbuf, rmark, sc = B[0], B[1], B[7], B[8], B[9], B[22]
    g = lit >> 1
    state = st[g]
    if state == TRUE or state == NEGATED:
        if state == (NEGATED if lit & 1 else TRUE):
            return 0
        reason_kind[lit] = rkind
        reason_a[lit] = ra
        reason_b[lit] = rb
        stamp = new_stamp(P, T, A, L, R, N, B)
        sc[CONF_LEN] = 0
        n = reason_into(P, T, A, L, R, N, B, lit, rbuf, rmark)
        for i in range(n):
            conf_add(P, T, A, L, R, N, B, rbuf[i], stamp)
        conf_add(P, T, A, L, R, N, B, lit ^ 1, stamp)
        set_mask(P, T, A, L, R, N, B, conf_mask, mkind, marg)
        return 1
    stamp = new_stamp(P, T, A, L, R, N, B)
    if insert(P, T, A, L, R, N, B, lit, stamp):
        reason_kind[lit] = rkind
        reason_a[lit] = ra
        reason_b[lit] = rb
        n = reason_into(P, T, A, L, R, N, B, lit, rbuf, rmark)
        for i in range(n):
            conf_add(P, T, A, L, R, N, B, rbuf[i], stamp)
        set_mask(P, T, A, L, R, N, B, conf_mask, mkind, marg)
        return 1
    if state == REFUTED:
        raise AssertionError("refuted atom became consistent")
    k = owner[g]
    unknown[g] = False
    if lit & 1:
        st[g] = NEGATED
        nfalse[k] += 1
        queue[qp[1]] = k
        qp[1] += 1
    else:
        st[g] = TRUE
        nsat[k] += 1
        sat[k] = True
        phase[k] = g
    level_of[lit] = sc[LEVEL]
    reason_kind[lit] = rkind
    reason_a[lit] = ra
    reason_b[lit] = rb
    set_mask(P, T, A, L, R, N, B, kmask[lit], mkind, marg)
    trail[sc[TRAIL_LEN]] = lit
    sc[TRAIL_LEN] += 1
    undo_log[sc[UNDO_LEN]] = lit
    sc[UNDO_LEN] += 1
    watch(P, T, A, L, R, N, B, lit)
    return 0


@njit(cache=True, inline='always')
def forward_check(P, T, A, L, R, N, B):
    """Refute every unknown disjunct that would close a negative cycle."""
    source, target, lo, hi, owner = P[0], P[1], P[2], P[3], P[4]
    d = T[0]
    st, unknown, nfalse, refuted_at = A[0], A[1], A[3], A[7]
    undo_log = R[1]
    queue, qp, sc = B[0], B[1], B[22]
    n_g = P[0].shape[0]
    s = sc[STP_STATE]
    for g in range(n_g):
        if not unknown[g]:
            continue
        a = source[g]
        b = target[g]
        if d[s, b, a] < -hi[g] or d[s, a, b] < lo[g]:
            unknown[g] = False
            st[g] = REFUTED
            refuted_at[g] = s
            k = owner[g]
            nfalse[k] += 1
            queue[qp[1]] = k
            qp[1] += 1
            undo_log[sc[UNDO_LEN]] = ~g
            sc[UNDO_LEN] += 1


@njit(cache=True, _nrt=False)
def propagate(P, T, A, L, R, N, B):
    """Unit propagation and forward checking to a fixpoint; 1 on a conflict."""
    starts = P[5]
    st, nsat, nfalse = A[0], A[2], A[3]
    queue, qp, imp_lit, imp_ng = B[0], B[1], B[2], B[3]
    imp_top, conf_buf, conf_mark, conf_mask, sc = B[4], B[5], B[6], B[7], B[22]
    while True:
        if imp_top[0] > 0:  # first the literals implied by nogoods (a stack) …
            imp_top[0] -= 1
            lit = imp_lit[imp_top[0]]
            kind = 3
            arg = imp_ng[imp_top[0]]
        else:  # … then the queued constraints (units, dead ends), then forward checking
            if qp[0] == qp[1]:
                qp[0] = 0
                qp[1] = 0
                forward_check(P, T, A, L, R, N, B)
                if qp[1] == 0:
                    return 0
            lit = -1
            while qp[0] < qp[1]:
                k = queue[qp[0]]
                qp[0] += 1
                if nsat[k]:
                    continue
                size = starts[k + 1] - starts[k]
                nf = nfalse[k]
                if nf == size:
                    stamp = new_stamp(P, T, A, L, R, N, B)
                    n = 0
                    for g in range(starts[k], starts[k + 1]):
                        n = falsity_into(P, T, A, L, R, N, B, g, conf_buf, conf_mark, stamp, n)
                    sc[CONF_LEN] = n
                    set_mask(P, T, A, L, R, N, B, conf_mask, 1, k)
                    return 1
                if nf == size - 1:
                    unit = starts[k]
                    while st[unit] != UNKNOWN:
                        unit += 1
                    lit = 2 * unit
                    kind = 1
                    arg = k
                    break
            if lit < 0:
                continue
        if assign(P, T, A, L, R, N, B, lit, kind, arg, np.int64(0), (kind + 1) // 2, arg):
            return 1


@njit(cache=True, _nrt=False)
def backjump(P, T, A, L, R, N, B, level):

    owner = P[4]
    st, unknown, nsat, nfalse, sat = A[0], A[1], A[2], A[3], A[4]
    undo_log, ls_trail, ls_state, ls_undo, ls_pool = R[1], R[2], R[3], R[4], R[5]
    qp, imp_top, sc = B[1], B[4], B[22]
    log_len = ls_undo[level]
    for e in range(sc[UNDO_LEN] - 1, log_len - 1, -1):
        entry = undo_log[e]
        if entry >= 0:
            g = entry >> 1
            k = owner[g]
            if entry & 1:
                nfalse[k] -= 1
            else:
                nsat[k] -= 1
                if nsat[k] == 0:
                    sat[k] = False
        else:
            g = ~entry
            nfalse[owner[g]] -= 1
        st[g] = UNKNOWN
        unknown[g] = True
    sc[UNDO_LEN] = log_len
    sc[TRAIL_LEN] = ls_trail[level]
    sc[STP_STATE] = ls_state[level]
    sc[POOL_LEN] = ls_pool[level]
    sc[LEVEL] = level
    qp[0] = 0
    qp[1] = 0
    imp_top[0] = 0


@njit(cache=True, _nrt=False)
def analyse(P, T, A, L, R, N, B):
    """First-UIP analysis of the conflict: the nogood (UIP first) into ``learn_buf``
    and the backjump level into sc[BACK]; 0, or 1 when the conflict is at the root
    (inconsistent: the core mask is then in ``learn_mask``). Bumps the activity of
    every constraint the analysis meets."""
    owner = P[4]
    activity = A[5]
    level_of, kmask = L[0], L[4]
    trail = R[0]
    conf_buf, conf_mask, rbuf, rmark, seen, seen_list = B[5], B[7], B[8], B[9], B[12], B[13]
    keep, rest, amask, learn_buf, learn_mask, sc, fs = B[14], B[15], B[17], B[20], B[21], B[22], B[23]
    n_c = P[5].shape[0] - 1
    n_w = L[4].shape[1]
    for w in range(n_w):
        amask[w] = conf_mask[w]
    n_conf = sc[CONF_LEN]
    top = 0
    for i in range(n_conf):
        if level_of[conf_buf[i]] > top:
            top = level_of[conf_buf[i]]
    if top == 0:
        for i in range(n_conf):
            root_into(P, T, A, L, R, N, B, conf_buf[i], amask)
        for w in range(n_w):
            learn_mask[w] = amask[w]
        return 1
    sstamp = new_stamp(P, T, A, L, R, N, B)
    n_seen = 0
    n_rest = 0
    count = 0
    buf = conf_buf  # the literals met next: the conflict's, then each resolved literal's reason
    n = n_conf
    i = sc[TRAIL_LEN] - 1
    while True:
        for r in range(n):
            y = buf[r]
            if seen[y] == sstamp:
                continue
            seen[y] = sstamp
            seen_list[n_seen] = y
            n_seen += 1
            lv = level_of[y]
            if lv == top:
                count += 1
            elif lv:
                rest[n_rest] = y
                n_rest += 1
            else:
                root_into(P, T, A, L, R, N, B, y, amask)
        x = trail[i]  # the latest top-level literal met, on the trail
        while seen[x] != sstamp or level_of[x] != top:
            i -= 1
            x = trail[i]
        i -= 1
        count -= 1
        if count == 0:
            uip = x
            break
        for w in range(n_w):
            amask[w] |= kmask[x, w]
        n = reason_into(P, T, A, L, R, N, B, x, rbuf, rmark)
        buf = rbuf
    bump = fs[0]
    for r in range(n_seen):
        activity[owner[seen_list[r] >> 1]] += bump
    fs[0] = bump * ACTIVITY_GROWTH
    if fs[0] > 1e100:
        for k in range(n_c):
            activity[k] /= 1e100
        fs[0] /= 1e100
    kstamp = new_stamp(P, T, A, L, R, N, B)
    for r in range(n_rest):
        keep[rest[r]] = kstamp
    keep[uip] = kstamp
    for r in range(n_rest):
        x = rest[r]
        n = reason_into(P, T, A, L, R, N, B, x, rbuf, rmark)
        if n == 0:
            continue
        redundant = True
        for q in range(n):
            y = rbuf[q]
            if keep[y] != kstamp and level_of[y] != 0:
                redundant = False
                break
        if redundant:
            keep[x] = 0
            for w in range(n_w):
                amask[w] |= kmask[x, w]
            for q in range(n):
                if level_of[rbuf[q]] == 0:
                    root_into(P, T, A, L, R, N, B, rbuf[q], amask)
    n_keep = 0
    for r in range(n_rest):  # kept literals by decreasing level (insertion sort, stable)
        x = rest[r]
        if keep[x] != kstamp:
            continue
        p = n_keep
        while p > 0 and level_of[learn_buf[p]] < level_of[x]:
            learn_buf[p + 1] = learn_buf[p]
            p -= 1
        learn_buf[p + 1] = x
        n_keep += 1
    learn_buf[0] = uip
    sc[LEARN_LEN] = n_keep + 1
    sc[BACK] = level_of[learn_buf[1]] if n_keep else 0
    for w in range(n_w):
        learn_mask[w] = amask[w]
    return 0


@njit(cache=True, inline='always')
def reduce(P, T, A, L, R, N, B):
    """Forget the worse half of the deletable nogoods (high LBD, old first): sort them by
    (LBD, −id) in place (Shell sort) and drop the second half."""
    ng_deleted, learned_lbd, learned_id = N[4], N[6], N[7]
    sc = B[22]
    m = sc[N_LEARNED]
    shift = np.int64(1) << 32
    gap = m // 2
    while gap > 0:
        for i in range(gap, m):
            lbd = learned_lbd[i]
            ng = learned_id[i]
            key = lbd * shift - ng
            j = i
            while j >= gap and learned_lbd[j - gap] * shift - learned_id[j - gap] > key:
                learned_lbd[j] = learned_lbd[j - gap]
                learned_id[j] = learned_id[j - gap]
                j -= gap
            learned_lbd[j] = lbd
            learned_id[j] = ng
        gap //= 2
    half = m // 2
    for r in range(half, m):
        ng_deleted[learned_id[r]] = True
    sc[N_LEARNED] = half
    sc[REDUCTIONS] += 1
    sc[NEXT_REDUCE] = sc[CONFLICTS] + REDUCE_FIRST + REDUCE_GROWTH * sc[REDUCTIONS]


@njit(cache=True, inline='always')
def learn(P, T, A, L, R, N, B):
    """Record the analysed nogood and queue the negation of its UIP as implied by it."""
    level_of, watch_head = L[0], L[6]
    ng_lits, ng_start, ng_len, ng_mask = N[0], N[1], N[2], N[3]
    ng_deleted, wnext, learned_lbd, learned_id = N[4], N[5], N[6], N[7]
    imp_lit, imp_ng, imp_top, level_seen, learn_buf, learn_mask, sc = B[2], B[3], B[4], B[16], B[20], B[21], B[22]
    n_w = L[4].shape[1]
    ng = sc[N_NG]
    base = sc[NG_POOL]
    size = sc[LEARN_LEN]
    for i in range(size):
        ng_lits[base + i] = learn_buf[i]
    ng_start[ng] = base
    ng_len[ng] = size
    for w in range(n_w):
        ng_mask[ng, w] = learn_mask[w]
    ng_deleted[ng] = False
    sc[N_NG] = ng + 1
    sc[NG_POOL] = base + size
    lstamp = new_stamp(P, T, A, L, R, N, B)
    lbd = 1
    for i in range(1, size):
        lv = level_of[learn_buf[i]]
        if level_seen[lv] != lstamp:
            level_seen[lv] = lstamp
            lbd += 1
    if lbd > 2:
        learned_lbd[sc[N_LEARNED]] = lbd
        learned_id[sc[N_LEARNED]] = ng
        sc[N_LEARNED] += 1
    if sc[CONFLICTS] >= sc[NEXT_REDUCE]:
        reduce(P, T, A, L, R, N, B)
    if size > 1:
        wnext[2 * ng] = watch_head[learn_buf[0]]
        watch_head[learn_buf[0]] = 2 * ng
        wnext[2 * ng + 1] = watch_head[learn_buf[1]]
        watch_head[learn_buf[1]] = 2 * ng + 1
    imp_lit[imp_top[0]] = learn_buf[0] ^ 1  # implied by the nogood: propagation asserts it
    imp_ng[imp_top[0]] = ng
    imp_top[0] += 1


@njit(cache=True, inline='always')
def after_conflict(P, T, A, L, R, N, B):
    """Learn, propagate and maybe restart; 1 on a new conflict."""
    sc = B[22]
    learn(P, T, A, L, R, N, B)
    if propagate(P, T, A, L, R, N, B):
        return 1
    if sc[CONFLICTS] >= sc[NEXT_RESTART] and sc[LEVEL] > 0:
        sc[RESTARTS] += 1
        sc[NEXT_RESTART] = sc[CONFLICTS] + RESTART_BASE * luby(sc[RESTARTS])
        backjump(P, T, A, L, R, N, B, np.int64(0))
        return propagate(P, T, A, L, R, N, B)
    return 0


@njit(cache=True, inline='always')
def decide(P, T, A, L, R, N, B):
    """The next decision literal, or −1 when every constraint has a true or entailed
    disjunct: the open constraint most active in recent conflicts; its last choice
    (phase saving), else its open disjunct with the most slack."""
    source, target, lo, hi, starts = P[0], P[1], P[2], P[3], P[5]
    d = T[0]
    st, sat, activity, phase = A[0], A[4], A[5], A[6]
    sc = B[22]
    n_c = P[5].shape[0] - 1
    s = sc[STP_STATE]
    best = -1
    for k in range(n_c):
        if sat[k]:
            continue
        entailed = False
        for g in range(starts[k], starts[k + 1]):
            if d[s, source[g], target[g]] <= hi[g] and -d[s, target[g], source[g]] >= lo[g]:
                entailed = True
                break
        if not entailed and (best < 0 or activity[best] < activity[k]):
            best = k
    if best < 0:
        return -1
    if phase[best] >= 0 and st[phase[best]] == UNKNOWN:
        return 2 * phase[best]
    choice = -1
    best_slack = -np.inf
    for g in range(starts[best], starts[best + 1]):
        if st[g] != UNKNOWN:
            continue
        slack = min(hi[g] + d[s, target[g], source[g]], d[s, source[g], target[g]] - lo[g])
        if choice < 0 or slack > best_slack:
            choice = g
            best_slack = slack
    return 2 * choice


@njit(cache=True, _nrt=False)
def search(P, T, A, L, R, N, B, budget):
    """The search loop of :func:`run` (which allocates its scratch ``B``)."""
    n_c = P[5].shape[0] - 1
    n_l = 2 * P[0].shape[0]
    n_ng = N[2].shape[0]
    sc = B[22]
    queue, qp = B[0], B[1]
    end = sc[CONFLICTS] + sc[DECISIONS] + budget
    in_conflict = 0
    if sc[MODE] == FRESH:
        for k in range(n_c):
            queue[k] = k
        qp[1] = n_c
        in_conflict = propagate(P, T, A, L, R, N, B)
    elif sc[MODE] == LEARN:
        in_conflict = after_conflict(P, T, A, L, R, N, B)
    sc[MODE] = NORMAL
    while True:
        while in_conflict:
            sc[CONFLICTS] += 1
            if analyse(P, T, A, L, R, N, B):
                return INCONSISTENT
            backjump(P, T, A, L, R, N, B, sc[BACK])
            if sc[N_NG] + 1 > n_ng or sc[NG_POOL] + sc[LEARN_LEN] > N[0].shape[0]:
                sc[MODE] = LEARN
                return GROW
            in_conflict = after_conflict(P, T, A, L, R, N, B)
        if sc[CONFLICTS] + sc[DECISIONS] >= end:
            return CONTINUE
        if sc[POOL_LEN] + n_l + 1 > R[6].shape[0]:  # room for a refuted decision's reason
            return GROW
        lit = decide(P, T, A, L, R, N, B)
        if lit < 0:
            return CONSISTENT
        sc[DECISIONS] += 1
        level = sc[LEVEL]
        ls_trail, ls_state, ls_undo, ls_pool, rpool = R[2], R[3], R[4], R[5], R[6]
        ls_trail[level] = sc[TRAIL_LEN]
        ls_state[level] = sc[STP_STATE]
        ls_undo[level] = sc[UNDO_LEN]
        ls_pool[level] = sc[POOL_LEN]
        sc[LEVEL] = level + 1
        none = np.int64(0)
        in_conflict = assign(P, T, A, L, R, N, B, lit, none, none, none, none, none)
        if in_conflict:  # the theory rules the decision out: its negation is implied
            sc[LEVEL] = level
            conf_buf = B[5]
            start = sc[POOL_LEN]
            for i in range(sc[CONF_LEN]):
                rpool[start + i] = conf_buf[i]
            sc[POOL_LEN] = start + sc[CONF_LEN]
            in_conflict = assign(P, T, A, L, R, N, B, lit ^ 1, np.int64(2), start, sc[CONF_LEN], none, none)
        if not in_conflict:
            in_conflict = propagate(P, T, A, L, R, N, B)


@njit(cache=True)
def run(P, T, A, L, R, N, learn_buf, learn_mask, sc, fs, budget):
    """Advance the search by at most ``budget`` conflicts + decisions: CONTINUE (call
    again), CONSISTENT (the solution is matrix ``T[0][sc[STP_STATE]]``), INCONSISTENT
    (the core's constraint mask is ``learn_mask``) or GROW (enlarge the nogood arrays or
    the reason pool ``rpool``, call again).

    P: source, target, lo, hi, owner, starts (n_c + 1 bounds), lit_ne, lit_u, lit_v, lit_w;
    T: d, via, edge_u, edge_v, edge_tag; A: st, unknown, nsat, nfalse, sat, activity,
    phase, refuted_at; L: level_of, reason_kind, reason_a, reason_b, kmask, root_mask,
    watch_head; R: trail, undo_log, ls_trail, ls_state, ls_undo, ls_pool, rpool;
    N: ng_lits, ng_start, ng_len, ng_mask, ng_deleted, wnext, learned_lbd, learned_id."""
    n_g = P[0].shape[0]
    n_c = P[5].shape[0] - 1
    n_l = 2 * n_g
    n_w = L[4].shape[1]
    n_ng = N[2].shape[0]
    i64 = np.int64
    # per-call scratch (empty at every return point), then the four buffers that persist
    B = (np.empty(n_c + n_g + 1, dtype=i64),  # queue: constraints to test for unit / dead end
         np.zeros(2, dtype=i64),  # qp: its head and tail
         np.empty(2 * n_ng + 2, dtype=i64), np.empty(2 * n_ng + 2, dtype=i64),  # imp_lit, imp_ng:
         np.zeros(1, dtype=i64),  # imp_top: the stack of literals implied by nogoods
         np.empty(n_l + 1, dtype=i64), np.zeros(n_l, dtype=i64),  # conf_buf, conf_mark: the conflict
         np.zeros(n_w, dtype=np.uint64),  # conf_mask: its constraints
         np.empty(n_l + 1, dtype=i64), np.zeros(n_l, dtype=i64),  # rbuf, rmark: one literal's reason
         np.empty(n_l + 1, dtype=i64), np.zeros(n_l, dtype=i64),  # rbuf2, rmark2: a root literal's
         np.zeros(n_l, dtype=i64), np.empty(n_l + 1, dtype=i64),  # seen, seen_list (analysis)
         np.zeros(n_l, dtype=i64), np.empty(n_l + 1, dtype=i64),  # keep, rest (analysis)
         np.zeros(n_g + 2, dtype=i64),  # level_seen (LBD)
         np.zeros(n_w, dtype=np.uint64),  # amask: the analysed nogood's constraints
         np.empty((2 * T[0].shape[0] + 4, 3), dtype=i64),  # provenance walk stack
         np.zeros(1, dtype=i64),  # stamps
         learn_buf, learn_mask, sc, fs)
    return search(P, T, A, L, R, N, B, budget)
