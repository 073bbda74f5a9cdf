/* The group-move search of orthogonal assemblies, compiled (docs/design.md, "Orthogonal
 * assemblies"; the move model of assemblyplan.planners.moves, and the complete disassembly of
 * paper §5.3 in that model, assemblyplan.planners.move_tree, which call it).
 *
 * A Frame holds an assembly's obstacle boxes by pair of parts and what is read off them: the
 * free distance of a pair along every axis direction at a relative offset (the nearest box whose
 * interior the offset is strictly inside across the other axes and whose face is ahead; cached
 * per pair and offset, the offset clipped to one step beyond the pair's boxes, where every
 * farther offset meets the same faces) and each pair's sorted faces along each axis (made when
 * first needed). Both depend on the pair only, so every search of the frame shares them: the
 * search of the whole assembly and those of its subassemblies (the parts of a search are a
 * subset; the pairs with a part outside it are not obstacles of that search).
 *
 * A search is breadth first over configurations (every part's offset, in the frame's units): at
 * each, for every axis direction e (+x, -x, +y, ...), the parts that push the base are found
 * from the pairs blocked along e (a fixed point on bit masks), and every union of closures of
 * the other parts under pushing is a group that can move; a group's reach is the least free
 * distance from a member to a part outside; a group that reaches infinity separates (the caller
 * may accept it or not); otherwise it stops at every whole step up to small_steps on a lattice,
 * else at every alignment of its faces with the other parts' faces on the way. Configurations
 * are identified by their offsets in whole steps (or rounded to the key step off a lattice) in a
 * hash set compared in full. The order of everything is that of expanding the queue one
 * configuration at a time: directions in order, groups smallest first (by size, then mask),
 * stops nearest first; the first configuration found of equal ones is kept.
 *
 * Frame(...).search() runs one search; Frame.disassemble() runs the complete disassembly: search,
 * split off the escaping group, search each group of more than one part where the search left
 * it, depth first, until a group is proved stuck or the budget is gone (then the groups not
 * searched are listed as left). Two Python callables pace them: tick(done, frontier) -> how many
 * more configurations may be expanded (0: stop; it spends the budget on the done ones, reports
 * progress and checks the time; called once more with frontier -1 when a search ends by itself,
 * to count the last ones) and, for disassemble, go() -> whether the budget lasts before each
 * subassembly;
 * accept(members, e) -> bool (None: accept every separation). Frame.distances() gives the free
 * distances at one configuration, and the module's groups() the groups of given push masks.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef uint64_t word;

/* ---------------------------------------------------------------------------------------- */
/* growable arrays */

typedef struct {
    void *data;
    size_t len, cap, size;
} Vec;

static int vec_reserve(Vec *v, size_t n) {
    if (n <= v->cap) return 0;
    size_t cap = v->cap ? v->cap : 64;
    while (cap < n) cap *= 2;
    void *d = realloc(v->data, cap * v->size);
    if (!d) return -1;
    v->data = d;
    v->cap = cap;
    return 0;
}

static void vec_free(Vec *v) {
    free(v->data);
    v->data = NULL;
    v->len = v->cap = 0;
}

/* ---------------------------------------------------------------------------------------- */
/* the frame and one search */

typedef struct {
    double t, key; /* a stop's distance, and what tells it from another */
    Py_ssize_t order;
} Stop;

typedef struct {
    PyObject_HEAD
    int k, D, ndir, W, exact, small_steps;
    double eps, key_step;
    Py_ssize_t npairs, nbox;
    int64_t *pi, *pj, *pstart, *pcount; /* per pair: parts, first box, boxes (owned copies) */
    double *lo, *hi;                    /* per box, D each */
    double *low, *high;                 /* per pair and axis: the clipping range */
    double **faces;                     /* per pair and axis: sorted distinct faces, or NULL */
    Py_ssize_t *nfaces;
    Py_ssize_t **incident; /* per part: pairs (2 p + (1 if first)) */
    Py_ssize_t *nincident;
    /* the distance cache: open addressing on (pair, clipped offset) */
    double *ckeys;  /* (cap, D) */
    int64_t *cpair; /* (cap,), -1 empty */
    double *cvals;  /* (cap, ndir) faces */
    size_t ccap, clen;
    /* on a lattice with few cells: a dense table, per pair a grid of offsets, of where each
       offset's faces are (1 + their row, 0: not yet computed; four bytes a cell, so a small
       search touches few pages of it), and the faces in rows of ndir in the order computed */
    int64_t *cell_base, *stride; /* per pair; per pair and axis */
    int32_t *dense;              /* (cells,) */
    Vec rows;                    /* doubles, ndir per row */
} Frame;

typedef struct {
    Frame *f;
    int k, D, ndir, W, base, exact, small_steps;
    uint64_t hash_mask; /* all ones; 0 makes every configuration clash (a test) */
    double eps, key_step;
    word *active;      /* the parts of this search */
    Py_ssize_t nact;   /* its pairs: both parts active */
    Py_ssize_t *act;
    /* the configurations: positions, identities, parents; a hash set of them */
    Vec pos, ident, parent;
    int64_t *slots;  /* the hash set: a configuration's index, -1 empty */
    uint64_t *shash; /* and its hash, compared before the identities */
    size_t scap;
    /* scratch */
    double *dist, *y, *Q;
    int64_t *id;
    word *push, *closures, *groups;
    Py_ssize_t gcap;
    int64_t *gslots; /* a hash set of the groups found (indices), for their unions; */
    uint32_t *gsgen; /* a slot is taken when its generation is this call's */
    uint32_t ggen;
    size_t gscap;
    double *stops; /* the stops of a move, and their candidates */
    Stop *cand;
    Py_ssize_t stops_cap;
} Search;

static const double INF = HUGE_VAL;

static uint64_t mix(uint64_t h) {
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ULL;
    h ^= h >> 33;
    return h;
}

static uint64_t hash_doubles(const double *x, int n, uint64_t h) {
    for (int c = 0; c < n; c++) {
        double v = x[c] == 0.0 ? 0.0 : x[c]; /* -0.0 and 0.0 alike */
        uint64_t b;
        memcpy(&b, &v, 8);
        h = mix(h ^ b) + 0x9e3779b97f4a7c15ULL;
    }
    return h;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ---------------------------------------------------------------------------------------- */
/* free distances and faces of a pair */

static void faces_direct(const Frame *s, Py_ssize_t p, const double *y, double *out) {
    int D = s->D;
    double eps = s->eps;
    for (int a = 0; a < D; a++) {
        out[2 * a] = INF;
        out[2 * a + 1] = -INF;
    }
    int64_t b0 = s->pstart[p], nb = s->pcount[p];
    for (int64_t b = b0; b < b0 + nb; b++) {
        const double *lo = s->lo + b * D, *hi = s->hi + b * D;
        int inside[3], count = 0;
        for (int c = 0; c < D; c++) {
            inside[c] = (y[c] > lo[c] + eps) && (y[c] < hi[c] - eps);
            count += inside[c];
        }
        for (int a = 0; a < D; a++) {
            if (count - inside[a] != D - 1) continue;
            if (y[a] <= lo[a] + eps && lo[a] < out[2 * a]) out[2 * a] = lo[a];
            if (y[a] >= hi[a] - eps && hi[a] > out[2 * a + 1]) out[2 * a + 1] = hi[a];
        }
    }
}

static int cache_grow(Frame *s) {
    size_t cap = s->ccap ? 2 * s->ccap : 1024;
    int D = s->D, nd = s->ndir;
    double *keys = malloc(cap * D * sizeof(double));
    int64_t *pair = malloc(cap * sizeof(int64_t));
    double *vals = malloc(cap * nd * sizeof(double));
    if (!keys || !pair || !vals) {
        free(keys);
        free(pair);
        free(vals);
        return -1;
    }
    for (size_t t = 0; t < cap; t++) pair[t] = -1;
    for (size_t t = 0; t < s->ccap; t++) {
        if (s->cpair[t] < 0) continue;
        uint64_t h = hash_doubles(s->ckeys + t * D, D, (uint64_t)s->cpair[t]);
        size_t at = h & (cap - 1);
        while (pair[at] >= 0) at = (at + 1) & (cap - 1);
        pair[at] = s->cpair[t];
        memcpy(keys + at * D, s->ckeys + t * D, D * sizeof(double));
        memcpy(vals + at * nd, s->cvals + t * nd, nd * sizeof(double));
    }
    free(s->ckeys);
    free(s->cpair);
    free(s->cvals);
    s->ckeys = keys;
    s->cpair = pair;
    s->cvals = vals;
    s->ccap = cap;
    return 0;
}

#define CACHE_LIMIT (1u << 19) /* entries of the distance cache (about 40 MB), then computed each time */

#define DENSE_LIMIT (1 << 21)

/* The free distances (ndir) of pair p at relative offset y. */
static int pair_distances(Frame *s, Py_ssize_t p, const double *y, double *out) {
    int D = s->D, nd = s->ndir;
    double key[3] = {0.0, 0.0, 0.0}, faces[6];
    for (int c = 0; c < D; c++) {
        double v = y[c], l = s->low[p * D + c], h = s->high[p * D + c];
        key[c] = v < l ? l : (v > h ? h : v);
    }
    const double *f = NULL;
    if (s->dense) {
        int64_t at = s->cell_base[p];
        for (int c = 0; c < D; c++)
            at += ((int64_t)key[c] - (int64_t)s->low[p * D + c]) * s->stride[p * D + c];
        if (!s->dense[at]) {
            size_t row = s->rows.len / nd;
            if (row >= INT32_MAX || vec_reserve(&s->rows, (row + 1) * nd) < 0) return -1;
            faces_direct(s, p, key, (double *)s->rows.data + row * nd);
            s->rows.len += nd;
            s->dense[at] = (int32_t)(row + 1);
        }
        f = (const double *)s->rows.data + (size_t)(s->dense[at] - 1) * nd;
    } else if (s->ccap) {
        uint64_t hsh = hash_doubles(key, D, (uint64_t)p);
        size_t at = hsh & (s->ccap - 1);
        while (s->cpair[at] >= 0) {
            if (s->cpair[at] == p && memcmp(s->ckeys + at * D, key, D * sizeof(double)) == 0) {
                f = s->cvals + at * nd;
                break;
            }
            at = (at + 1) & (s->ccap - 1);
        }
        if (!f) {
            faces_direct(s, p, key, faces);
            f = faces;
            if (s->clen < CACHE_LIMIT) {
                if (2 * (s->clen + 1) > s->ccap) {
                    if (cache_grow(s) < 0) return -1;
                    at = hsh & (s->ccap - 1);
                    while (s->cpair[at] >= 0) at = (at + 1) & (s->ccap - 1);
                }
                s->cpair[at] = p;
                memcpy(s->ckeys + at * D, key, D * sizeof(double));
                memcpy(s->cvals + at * nd, faces, nd * sizeof(double));
                s->clen++;
            }
        }
    } else {
        faces_direct(s, p, key, faces);
        f = faces;
    }
    for (int a = 0; a < D; a++) {
        double ahead = f[2 * a] - y[a], behind = y[a] - f[2 * a + 1];
        out[2 * a] = ahead > 0.0 ? ahead : 0.0;
        out[2 * a + 1] = behind > 0.0 ? behind : 0.0;
    }
    return 0;
}

/* The sorted distinct faces of pair p along axis a (made on first use; NULL: out of memory). */
static const double *pair_faces(Frame *s, Py_ssize_t p, int a, Py_ssize_t *n) {
    int D = s->D;
    double *f = s->faces[p * D + a];
    if (!f) {
        int64_t b0 = s->pstart[p], nb = s->pcount[p];
        f = malloc(2 * nb * sizeof(double));
        if (!f) return NULL;
        for (int64_t b = 0; b < nb; b++) {
            f[2 * b] = s->lo[(b0 + b) * D + a];
            f[2 * b + 1] = s->hi[(b0 + b) * D + a];
        }
        qsort(f, (size_t)(2 * nb), sizeof(double), cmp_double);
        Py_ssize_t m = 0;
        for (Py_ssize_t q = 0; q < 2 * nb; q++)
            if (m == 0 || f[q] != f[m - 1]) f[m++] = f[q];
        s->faces[p * D + a] = f;
        s->nfaces[p * D + a] = m;
    }
    *n = s->nfaces[p * D + a];
    return f;
}

/* ---------------------------------------------------------------------------------------- */
/* masks of W words */

static inline int bit(const word *m, int i) { return (int)((m[i >> 6] >> (i & 63)) & 1u); }
static inline void setbit(word *m, int i) { m[i >> 6] |= (word)1 << (i & 63); }

static int popcount(const word *m, int W) {
    int n = 0;
    for (int w = 0; w < W; w++) n += __builtin_popcountll(m[w]);
    return n;
}

/* -1, 0, 1: by size, then by value (most significant word first) */
static int mask_cmp(const word *a, const word *b, int W) {
    int pa = popcount(a, W), pb = popcount(b, W);
    if (pa != pb) return pa < pb ? -1 : 1;
    for (int w = W - 1; w >= 0; w--)
        if (a[w] != b[w]) return a[w] < b[w] ? -1 : 1;
    return 0;
}

static uint64_t mask_hash(const word *m, int W) {
    uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (int w = 0; w < W; w++) h = (h ^ m[w]) * 0x100000001b3ULL;
    return mix(h);
}

/* Add mask m to the groups unless it is there (the hash set s->gslots over s->groups[0..*ng]);
 * 1 if added, 0 if there, -1 out of memory. */
static int add_group(Search *s, Py_ssize_t *ng, const word *m) {
    int W = s->W;
    uint32_t gen = s->ggen;
    if (2 * (size_t)(*ng + 1) > s->gscap) { /* grow and rehash */
        size_t cap = s->gscap ? 2 * s->gscap : 64;
        int64_t *slots = malloc(cap * sizeof(int64_t));
        uint32_t *gens = calloc(cap, sizeof(uint32_t));
        if (!slots || !gens) {
            free(slots);
            free(gens);
            return -1;
        }
        for (Py_ssize_t g = 0; g < *ng; g++) {
            size_t at = mask_hash(s->groups + g * W, W) & (cap - 1);
            while (gens[at] == gen) at = (at + 1) & (cap - 1);
            slots[at] = g;
            gens[at] = gen;
        }
        free(s->gslots);
        free(s->gsgen);
        s->gslots = slots;
        s->gsgen = gens;
        s->gscap = cap;
    }
    size_t at = mask_hash(m, W) & (s->gscap - 1);
    while (s->gsgen[at] == gen) {
        if (memcmp(s->groups + s->gslots[at] * W, m, W * sizeof(word)) == 0) return 0;
        at = (at + 1) & (s->gscap - 1);
    }
    if (*ng == s->gcap) {
        word *n = realloc(s->groups, 2 * s->gcap * W * sizeof(word));
        if (!n) return -1;
        s->groups = n;
        s->gcap *= 2;
    }
    memcpy(s->groups + *ng * W, m, W * sizeof(word));
    s->gslots[at] = *ng;
    s->gsgen[at] = gen;
    (*ng)++;
    return 1;
}

static int W_sort;
static int cmp_groups(const void *a, const void *b) {
    return mask_cmp((const word *)a, (const word *)b, W_sort);
}

/* The groups of one configuration and direction into s->groups: every union of closures of
 * the parts of the search that do not push the base, smallest first; how many (-1: out of
 * memory). */
static Py_ssize_t groups_of(Search *s, const word *push) {
    int k = s->k, W = s->W;
    word reach[W], free_[W], tmp[W];
    memset(reach, 0, sizeof(reach));
    setbit(reach, s->base);
    for (int grew = 1; grew;) { /* the parts that push the base, directly or through others */
        grew = 0;
        for (int i = 0; i < k; i++) {
            if (bit(reach, i) || !bit(s->active, i)) continue;
            const word *pm = push + (size_t)i * W;
            for (int w = 0; w < W; w++)
                if (pm[w] & reach[w]) {
                    setbit(reach, i);
                    grew = 1;
                    break;
                }
        }
    }
    for (int w = 0; w < W; w++) free_[w] = ~reach[w] & s->active[w];
    int nfree = popcount(free_, W);
    if (nfree == 0) return 0;
    if (s->gcap < 1 && (s->groups = realloc(s->groups, 64 * W * sizeof(word))) == NULL) return -1;
    if (s->gcap < 1) s->gcap = 64;
    if (nfree == 1) {
        memcpy(s->groups, free_, W * sizeof(word));
        return 1;
    }
    /* closures of each free part, in the order of the parts */
    int nc = 0;
    for (int i = 0; i < k; i++) {
        if (!bit(free_, i)) continue;
        word *c = s->closures + (size_t)nc * W;
        memset(c, 0, W * sizeof(word));
        setbit(c, i);
        for (int grew = 1; grew;) {
            grew = 0;
            for (int j = 0; j < k; j++) {
                if (!bit(c, j)) continue;
                const word *pm = push + (size_t)j * W;
                for (int w = 0; w < W; w++) {
                    word add = pm[w] & ~c[w];
                    if (add) {
                        c[w] |= add;
                        grew = 1;
                    }
                }
            }
        }
        nc++;
    }
    /* unions of closures: closed under union with every closure */
    Py_ssize_t ng = 0;
    if (++s->ggen == 0) { /* a new generation empties the set (the counter wrapped: clear) */
        if (s->gsgen) memset(s->gsgen, 0, s->gscap * sizeof(uint32_t));
        s->ggen = 1;
    }
    for (int t = 0; t < nc; t++) /* distinct closures first */
        if (add_group(s, &ng, s->closures + (size_t)t * W) < 0) return -1;
    for (Py_ssize_t g = 0; g < ng; g++) {
        for (int t = 0; t < nc; t++) {
            const word *c = s->closures + (size_t)t * W;
            for (int w = 0; w < W; w++) tmp[w] = s->groups[g * W + w] | c[w];
            if (add_group(s, &ng, tmp) < 0) return -1;
        }
    }
    W_sort = W;
    qsort(s->groups, (size_t)ng, W * sizeof(word), cmp_groups);
    return ng;
}

/* ---------------------------------------------------------------------------------------- */
/* the configurations seen */

static uint64_t ident_hash(const int64_t *id, int n) {
    uint64_t h = 1469598103934665603ULL;
    for (int c = 0; c < n; c++) h = (h ^ (uint64_t)id[c]) * 0x100000001b3ULL;
    return mix(h);
}

static int seen_grow(Search *s) {
    size_t cap = s->scap ? 2 * s->scap : 1024;
    int64_t *slots = malloc(cap * sizeof(int64_t));
    uint64_t *hashes = malloc(cap * sizeof(uint64_t));
    if (!slots || !hashes) {
        free(slots);
        free(hashes);
        return -1;
    }
    for (size_t t = 0; t < cap; t++) slots[t] = -1;
    for (size_t t = 0; t < s->scap; t++) {
        if (s->slots[t] < 0) continue;
        size_t at = s->shash[t] & (cap - 1);
        while (slots[at] >= 0) at = (at + 1) & (cap - 1);
        slots[at] = s->slots[t];
        hashes[at] = s->shash[t];
    }
    free(s->slots);
    free(s->shash);
    s->slots = slots;
    s->shash = hashes;
    s->scap = cap;
    return 0;
}

/* Keep configuration Q (k * D offsets) unless seen; 1 if new, 0 if not, -1 on failure. */
static int seen_add(Search *s, const double *Q, int64_t parent) {
    int kd = s->k * s->D;
    int64_t *id = s->id;
    if (s->exact) /* whole steps already */
        for (int c = 0; c < kd; c++) id[c] = (int64_t)Q[c];
    else
        for (int c = 0; c < kd; c++) id[c] = (int64_t)nearbyint(Q[c] / s->key_step);
    uint64_t h = ident_hash(id, kd) & s->hash_mask;
    if (2 * (s->parent.len + 1) > s->scap && seen_grow(s) < 0) return -1;
    size_t at = h & (s->scap - 1);
    const int64_t *ident = s->ident.data;
    while (s->slots[at] >= 0) {
        if (s->shash[at] == h && memcmp(ident + s->slots[at] * kd, id, kd * sizeof(int64_t)) == 0)
            return 0;
        at = (at + 1) & (s->scap - 1);
    }
    size_t n = s->parent.len;
    if (vec_reserve(&s->pos, (n + 1) * kd) < 0 || vec_reserve(&s->ident, (n + 1) * kd) < 0 ||
        vec_reserve(&s->parent, n + 1) < 0)
        return -1;
    memcpy((double *)s->pos.data + n * kd, Q, kd * sizeof(double));
    memcpy((int64_t *)s->ident.data + n * kd, id, kd * sizeof(int64_t));
    ((int64_t *)s->parent.data)[n] = parent;
    s->pos.len += kd;
    s->ident.len += kd;
    s->parent.len = n + 1;
    s->slots[at] = (int64_t)n;
    s->shash[at] = h;
    return 1;
}

/* ---------------------------------------------------------------------------------------- */
/* stops */

static int cmp_stop_key(const void *a, const void *b) {
    const Stop *x = a, *y = b;
    if (x->key != y->key) return x->key < y->key ? -1 : 1;
    return (x->order > y->order) - (x->order < y->order);
}

static int push_stop(Search *s, Py_ssize_t *n, double t) {
    Py_ssize_t m = *n;
    if (m == s->stops_cap) {
        Py_ssize_t cap = s->stops_cap ? 2 * s->stops_cap : 64;
        Stop *d = realloc(s->cand, cap * sizeof(Stop));
        double *e = realloc(s->stops, cap * sizeof(double));
        if (d) s->cand = d;
        if (e) s->stops = e;
        if (!d || !e) return -1;
        s->stops_cap = cap;
    }
    s->cand[m].t = t;
    s->cand[m].key = s->exact ? t : nearbyint(t / s->key_step);
    s->cand[m].order = m;
    *n = m + 1;
    return 0;
}

/* One stop per alignment (per key step off a lattice), the first found of each, nearest first:
 * the candidates' times into s->stops; how many. */
static Py_ssize_t distinct_stops(Search *s, Py_ssize_t n) {
    qsort(s->cand, (size_t)n, sizeof(Stop), cmp_stop_key);
    Py_ssize_t m = 0;
    for (Py_ssize_t q = 0; q < n; q++)
        if (q == 0 || s->cand[q].key != s->cand[q - 1].key) s->stops[m++] = s->cand[q].t;
    qsort(s->stops, (size_t)m, sizeof(double), cmp_double);
    return m;
}

/* lower_bound / upper_bound */
static Py_ssize_t first_at_least(const double *f, Py_ssize_t n, double v) {
    Py_ssize_t lo = 0, hi = n;
    while (lo < hi) {
        Py_ssize_t mid = (lo + hi) / 2;
        if (f[mid] < v) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

static Py_ssize_t first_above(const double *f, Py_ssize_t n, double v) {
    Py_ssize_t lo = 0, hi = n;
    while (lo < hi) {
        Py_ssize_t mid = (lo + hi) / 2;
        if (f[mid] <= v) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

/* The stops of group g along e from configuration P (pair offsets in s->y): every alignment of
 * a moving face with a standing one within the reach, nearest first; how many (-1: memory). */
static Py_ssize_t stops_of(Search *s, const word *g, int e, double t_max) {
    int a = e / 2, up = e % 2 == 0, D = s->D;
    double eps = s->eps;
    Frame *f = s->f;
    Py_ssize_t n = 0;
    for (int i = 0; i < s->k; i++) {
        if (!bit(g, i)) continue;
        for (Py_ssize_t t = 0; t < f->nincident[i]; t++) {
            Py_ssize_t code = f->incident[i][t], p = code / 2;
            int first = (int)(code % 2);
            int j = first ? (int)f->pj[p] : (int)f->pi[p];
            if (bit(g, j) || !bit(s->active, j)) continue;
            Py_ssize_t nf;
            const double *fa = pair_faces(f, p, a, &nf);
            if (!fa) return -1;
            double ya = s->y[p * D + a];
            if (first == up) { /* the relative offset grows */
                Py_ssize_t lo = first_above(fa, nf, ya + eps), hi = first_above(fa, nf, ya + t_max + eps);
                for (Py_ssize_t q = lo; q < hi; q++)
                    if (push_stop(s, &n, fa[q] - ya) < 0) return -1;
            } else {
                Py_ssize_t lo = first_at_least(fa, nf, ya - t_max - eps), hi = first_at_least(fa, nf, ya - eps);
                for (Py_ssize_t q = lo; q < hi; q++)
                    if (push_stop(s, &n, ya - fa[q]) < 0) return -1;
            }
        }
    }
    return distinct_stops(s, n);
}

/* ---------------------------------------------------------------------------------------- */
/* a search: set-up and tear-down */

static void search_free(Search *s) {
    free(s->active);
    free(s->act);
    vec_free(&s->pos);
    vec_free(&s->ident);
    vec_free(&s->parent);
    free(s->slots);
    free(s->shash);
    free(s->dist);
    free(s->y);
    free(s->Q);
    free(s->id);
    free(s->push);
    free(s->closures);
    free(s->groups);
    free(s->gslots);
    free(s->gsgen);
    free(s->stops);
    free(s->cand);
    memset(s, 0, sizeof(*s));
}

/* A search of frame f over the parts of mask active (NULL: all), from base (active). 0, or -1
 * out of memory (s is then to be freed). */
static int search_init(Search *s, Frame *f, int base, const word *active) {
    memset(s, 0, sizeof(*s));
    int D = f->D, k = f->k, W = f->W;
    Py_ssize_t P = f->npairs;
    s->f = f;
    s->k = k;
    s->D = D;
    s->ndir = f->ndir;
    s->W = W;
    s->base = base;
    s->exact = f->exact;
    s->small_steps = f->small_steps;
    s->eps = f->eps;
    s->key_step = f->key_step;
    s->hash_mask = ~(uint64_t)0;
    s->pos.size = sizeof(double);
    s->ident.size = sizeof(int64_t);
    s->parent.size = sizeof(int64_t);
    s->active = calloc(W, sizeof(word));
    s->act = malloc((P + 1) * sizeof(Py_ssize_t));
    s->dist = malloc((P * s->ndir + 1) * sizeof(double));
    s->y = malloc((P * D + 1) * sizeof(double));
    s->Q = malloc(k * D * sizeof(double));
    s->id = malloc(k * D * sizeof(int64_t));
    s->push = malloc((size_t)k * W * sizeof(word));
    s->closures = malloc((size_t)k * W * sizeof(word));
    s->stops_cap = 64;
    s->stops = malloc(s->stops_cap * sizeof(double));
    s->cand = malloc(s->stops_cap * sizeof(Stop));
    if (!s->active || !s->act || !s->dist || !s->y || !s->Q || !s->id || !s->push ||
        !s->closures || !s->stops || !s->cand)
        return -1;
    if (active) memcpy(s->active, active, W * sizeof(word));
    else
        for (int i = 0; i < k; i++) setbit(s->active, i);
    for (Py_ssize_t p = 0; p < P; p++)
        if (bit(s->active, (int)f->pi[p]) && bit(s->active, (int)f->pj[p])) s->act[s->nact++] = p;
    return 0;
}

/* ---------------------------------------------------------------------------------------- */
/* the search */

static PyObject *members_of(const word *m, int k);

/* Expand configuration q; 1: an accepted separation (its e and group in *e_out, g_out), 0:
 * done, -1: failure (a Python exception is set). */
static int expand(Search *s, int64_t q, PyObject *accept, int *rejected, int *e_out, word *g_out) {
    int k = s->k, D = s->D, nd = s->ndir, W = s->W;
    Frame *f = s->f;
    const int64_t *pi = f->pi, *pj = f->pj;
    int kd = k * D;
    const double *Pq = (const double *)s->pos.data + q * kd;
    for (Py_ssize_t t = 0; t < s->nact; t++) {
        Py_ssize_t p = s->act[t];
        double *y = s->y + p * D;
        for (int c = 0; c < D; c++) y[c] = Pq[pi[p] * D + c] - Pq[pj[p] * D + c];
        if (pair_distances(f, p, y, s->dist + p * nd) < 0) {
            PyErr_NoMemory();
            return -1;
        }
    }
    for (int e = 0; e < nd; e++) {
        memset(s->push, 0, (size_t)k * W * sizeof(word));
        for (Py_ssize_t t = 0; t < s->nact; t++) {
            Py_ssize_t p = s->act[t];
            if (s->dist[p * nd + e] <= s->eps) setbit(s->push + pi[p] * W, (int)pj[p]);
            if (s->dist[p * nd + (e ^ 1)] <= s->eps) setbit(s->push + pj[p] * W, (int)pi[p]);
        }
        Py_ssize_t ng = groups_of(s, s->push);
        if (ng < 0) {
            PyErr_NoMemory();
            return -1;
        }
        for (Py_ssize_t gi = 0; gi < ng; gi++) {
            const word *g = s->groups + gi * W;
            double reach = INF;
            for (Py_ssize_t t = 0; t < s->nact; t++) {
                Py_ssize_t p = s->act[t];
                int mi = bit(g, (int)pi[p]), mj = bit(g, (int)pj[p]);
                if (mi && !mj && s->dist[p * nd + e] < reach) reach = s->dist[p * nd + e];
                if (mj && !mi && s->dist[p * nd + (e ^ 1)] < reach) reach = s->dist[p * nd + (e ^ 1)];
            }
            if (reach == INF) { /* the group escapes */
                int ok = 1;
                if (accept != Py_None) {
                    PyObject *members = members_of(g, k);
                    if (!members) return -1;
                    PyObject *r = PyObject_CallFunction(accept, "Oi", members, e);
                    Py_DECREF(members);
                    if (!r) return -1;
                    ok = PyObject_IsTrue(r);
                    Py_DECREF(r);
                    if (ok < 0) return -1;
                }
                if (ok) {
                    *e_out = e;
                    memcpy(g_out, g, W * sizeof(word));
                    return 1;
                }
                *rejected = 1;
                continue;
            }
            if (!(reach > s->eps)) continue;
            Py_ssize_t nstops;
            int a = e / 2;
            double sign = e % 2 == 0 ? 1.0 : -1.0;
            if (s->exact && reach <= s->small_steps) { /* small_steps <= the stops' room */
                nstops = (Py_ssize_t)reach;
                for (Py_ssize_t t = 0; t < nstops; t++) s->stops[t] = (double)(t + 1);
            } else {
                nstops = stops_of(s, g, e, reach);
                if (nstops < 0) {
                    PyErr_NoMemory();
                    return -1;
                }
            }
            for (Py_ssize_t t = 0; t < nstops; t++) {
                Pq = (const double *)s->pos.data + q * kd; /* may have moved */
                memcpy(s->Q, Pq, kd * sizeof(double));
                for (int i = 0; i < k; i++)
                    if (bit(g, i)) s->Q[i * D + a] += sign * s->stops[t];
                if (seen_add(s, s->Q, q) < 0) {
                    PyErr_NoMemory();
                    return -1;
                }
            }
        }
    }
    return 0;
}

typedef struct {
    int status; /* 0 interlocked, 1 separated, 2 stopped */
    int rejected, e;
    int64_t expanded, node;
    word *g; /* the escaping group (W words) */
} Outcome;

/* Run search s from start (k * D offsets) to its end. 0, or -1 with an exception set. */
static int run_search(Search *s, const double *start, PyObject *accept, PyObject *tick, Outcome *o) {
    o->status = 0;
    o->rejected = 0;
    o->e = -1;
    o->node = -1;
    int64_t head = 0;
    long allowance = 0, done = 0;
    if (seen_add(s, start, -1) < 0) {
        PyErr_NoMemory();
        return -1;
    }
    while ((size_t)head < s->parent.len) {
        if (allowance == 0) {
            PyObject *r = PyObject_CallFunction(tick, "ll", done, (long)(s->parent.len - head));
            if (!r) return -1;
            allowance = PyLong_AsLong(r);
            Py_DECREF(r);
            if (allowance == -1 && PyErr_Occurred()) return -1;
            done = 0;
            if (allowance <= 0) {
                o->status = 2;
                break;
            }
        }
        int r = expand(s, head, accept, &o->rejected, &o->e, o->g);
        if (r < 0) return -1;
        allowance--;
        done++;
        if (r == 1) {
            o->status = 1;
            o->node = head;
            break;
        }
        head++;
    }
    o->expanded = o->status == 1 ? head + 1 : head;
    if (o->status != 2) { /* the configurations expanded since the last tick: counted */
        PyObject *r = PyObject_CallFunction(tick, "ll", done, -1L);
        if (!r) return -1;
        Py_DECREF(r);
    }
    return 0;
}

static PyObject *bytes_of(const void *data, size_t n) {
    return PyBytes_FromStringAndSize((const char *)data, (Py_ssize_t)n);
}

/* The part indices of mask m as a list (NULL with an exception). */
static PyObject *members_of(const word *m, int k) {
    PyObject *out = PyList_New(0);
    if (!out) return NULL;
    for (int i = 0; i < k; i++) {
        if (!bit(m, i)) continue;
        PyObject *v = PyLong_FromLong(i);
        if (!v || PyList_Append(out, v) < 0) {
            Py_XDECREF(v);
            Py_DECREF(out);
            return NULL;
        }
        Py_DECREF(v);
    }
    return out;
}

/* A mask of W words from a sequence of part indices in [0, k) (-1 with an exception). */
static int mask_from(PyObject *seq, int k, int W, word *m, const char *what) {
    memset(m, 0, W * sizeof(word));
    PyObject *fast = PySequence_Fast(seq, what);
    if (!fast) return -1;
    Py_ssize_t n = PySequence_Fast_GET_SIZE(fast);
    for (Py_ssize_t t = 0; t < n; t++) {
        long i = PyLong_AsLong(PySequence_Fast_GET_ITEM(fast, t));
        if (i == -1 && PyErr_Occurred()) {
            Py_DECREF(fast);
            return -1;
        }
        if (i < 0 || i >= k) {
            Py_DECREF(fast);
            PyErr_Format(PyExc_ValueError, "%s: part %ld out of range", what, i);
            return -1;
        }
        setbit(m, (int)i);
    }
    Py_DECREF(fast);
    return 0;
}

/* ---------------------------------------------------------------------------------------- */
/* the Frame type */

static int get_buffer(PyObject *obj, Py_buffer *view, Py_ssize_t items, Py_ssize_t itemsize,
                      const char *what) {
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS) < 0) return -1;
    if (view->len != items * itemsize) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd bytes, got %zd", what, items * itemsize,
                     view->len);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

/* A copy of a buffer of items * 8 bytes (NULL with an exception). */
static void *copy_of(PyObject *obj, Py_ssize_t items, const char *what) {
    Py_buffer view;
    if (get_buffer(obj, &view, items, 8, what) < 0) return NULL;
    void *out = malloc((size_t)items * 8 + 8);
    if (!out) PyErr_NoMemory();
    else memcpy(out, view.buf, (size_t)items * 8);
    PyBuffer_Release(&view);
    return out;
}

static void frame_dealloc(Frame *s) {
    if (s->faces)
        for (Py_ssize_t t = 0; t < s->npairs * s->D; t++) free(s->faces[t]);
    free(s->faces);
    free(s->nfaces);
    if (s->incident)
        for (int i = 0; i < s->k; i++) free(s->incident[i]);
    free(s->incident);
    free(s->nincident);
    free(s->pi);
    free(s->pj);
    free(s->pstart);
    free(s->pcount);
    free(s->lo);
    free(s->hi);
    free(s->low);
    free(s->high);
    free(s->ckeys);
    free(s->cpair);
    free(s->cvals);
    free(s->cell_base);
    free(s->stride);
    free(s->dense);
    vec_free(&s->rows);
    Py_TYPE(s)->tp_free((PyObject *)s);
}

/* The clipping ranges, the pairs of every part and the distance table of a frame whose boxes
 * are in place. 0, or -1 out of memory. */
static int frame_setup(Frame *s) {
    int D = s->D, k = s->k;
    Py_ssize_t P = s->npairs;
    s->low = malloc((P * D + 1) * sizeof(double));
    s->high = malloc((P * D + 1) * sizeof(double));
    s->faces = calloc(P * D + 1, sizeof(double *));
    s->nfaces = calloc(P * D + 1, sizeof(Py_ssize_t));
    s->incident = calloc(k, sizeof(Py_ssize_t *));
    s->nincident = calloc(k, sizeof(Py_ssize_t));
    if (!s->low || !s->high || !s->faces || !s->nfaces || !s->incident || !s->nincident) return -1;
    for (Py_ssize_t p = 0; p < P; p++) {
        int64_t b0 = s->pstart[p], nb = s->pcount[p];
        for (int a = 0; a < D; a++) {
            double lo = INF, hi = -INF;
            for (int64_t b = b0; b < b0 + nb; b++) {
                if (s->lo[b * D + a] < lo) lo = s->lo[b * D + a];
                if (s->hi[b * D + a] > hi) hi = s->hi[b * D + a];
            }
            s->low[p * D + a] = lo - 1.0;
            s->high[p * D + a] = hi + 1.0;
        }
    }
    for (Py_ssize_t p = 0; p < P; p++) { /* per part its pairs, in the pairs' order */
        int ends[2] = {(int)s->pi[p], (int)s->pj[p]};
        for (int side = 0; side < 2; side++) {
            int i = ends[side];
            Py_ssize_t *l = realloc(s->incident[i], (s->nincident[i] + 1) * sizeof(Py_ssize_t));
            if (!l) return -1;
            s->incident[i] = l;
            l[s->nincident[i]++] = 2 * p + (side == 0);
        }
    }
    if (s->exact) { /* a dense table when the grids of offsets are small */
        s->cell_base = malloc((P + 1) * sizeof(int64_t));
        s->stride = malloc((P * D + 1) * sizeof(int64_t));
        if (!s->cell_base || !s->stride) return -1;
        int64_t total = 0;
        for (Py_ssize_t p = 0; p < P && total <= DENSE_LIMIT; p++) {
            int64_t size = 1;
            for (int c = D - 1; c >= 0; c--) {
                double width = s->high[p * D + c] - s->low[p * D + c] + 1.0;
                s->stride[p * D + c] = size;
                size = width * (double)size > (double)DENSE_LIMIT ? DENSE_LIMIT + 1 : size * (int64_t)width;
            }
            s->cell_base[p] = total;
            total += size;
        }
        if (total <= DENSE_LIMIT) {
            s->dense = calloc(total + 1, sizeof(int32_t));
            s->rows.size = sizeof(double);
            if (!s->dense) return -1;
            return 0;
        }
    }
    return cache_grow(s);
}

static PyObject *frame_new(PyTypeObject *type, PyObject *args, PyObject *kw) {
    static char *names[] = {"k",  "D",  "exact", "eps", "key_step", "small_steps", "lo",
                            "hi", "pi", "pj",    "pstart", "pcount", NULL};
    int k, D, exact, small_steps;
    double eps, key_step;
    PyObject *olo, *ohi, *opi, *opj, *ops, *opc;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "iipddiOOOOOO", names, &k, &D, &exact, &eps,
                                     &key_step, &small_steps, &olo, &ohi, &opi, &opj, &ops, &opc))
        return NULL;
    if (k < 1 || D < 1 || D > 3 || small_steps < 0 || small_steps > 64) {
        PyErr_SetString(PyExc_ValueError, "bad sizes");
        return NULL;
    }
    Frame *s = (Frame *)type->tp_alloc(type, 0);
    if (!s) return NULL;
    s->k = k;
    s->D = D;
    s->ndir = 2 * D;
    s->W = (k + 63) / 64;
    s->exact = exact;
    s->eps = eps;
    s->key_step = key_step;
    s->small_steps = small_steps;
    Py_buffer view;
    if (PyObject_GetBuffer(opi, &view, PyBUF_C_CONTIGUOUS) < 0) goto fail;
    s->npairs = view.len / 8;
    PyBuffer_Release(&view);
    if (!(s->pi = copy_of(opi, s->npairs, "pi")) || !(s->pj = copy_of(opj, s->npairs, "pj")) ||
        !(s->pstart = copy_of(ops, s->npairs, "pstart")) ||
        !(s->pcount = copy_of(opc, s->npairs, "pcount")))
        goto fail;
    for (Py_ssize_t p = 0; p < s->npairs; p++) { /* pairs of parts, boxes in order */
        if (s->pi[p] < 0 || s->pi[p] >= k || s->pj[p] < 0 || s->pj[p] >= k ||
            s->pi[p] == s->pj[p] || s->pstart[p] != s->nbox || s->pcount[p] < 1) {
            PyErr_Format(PyExc_ValueError, "pair %zd: bad parts or boxes", p);
            goto fail;
        }
        s->nbox += s->pcount[p];
    }
    if (!(s->lo = copy_of(olo, s->nbox * D, "lo")) || !(s->hi = copy_of(ohi, s->nbox * D, "hi")))
        goto fail;
    if (frame_setup(s) < 0) {
        PyErr_NoMemory();
        goto fail;
    }
    return (PyObject *)s;
fail:
    Py_DECREF(s);
    return NULL;
}

/* The start configuration: k * D doubles (NULL with an exception; *view to release). */
static const double *config_of(Frame *f, PyObject *obj, Py_buffer *view, const char *what) {
    if (get_buffer(obj, view, (Py_ssize_t)f->k * f->D, 8, what) < 0) return NULL;
    return view->buf;
}

static PyObject *frame_search(Frame *f, PyObject *args, PyObject *kw) {
    static char *names[] = {"base", "start", "accept", "tick", "parts", "collide", NULL};
    int base, collide = 0;
    PyObject *ostart, *accept, *tick, *parts = Py_None;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "iOOO|Op", names, &base, &ostart, &accept, &tick,
                                     &parts, &collide))
        return NULL;
    int W = f->W, k = f->k;
    word active[W];
    memset(active, 0, sizeof(active));
    if (parts == Py_None)
        for (int i = 0; i < k; i++) setbit(active, i);
    else if (mask_from(parts, k, W, active, "parts") < 0)
        return NULL;
    if (base < 0 || base >= k || !bit(active, base)) {
        PyErr_SetString(PyExc_ValueError, "the base is not a part of the search");
        return NULL;
    }
    Py_buffer view;
    const double *start = config_of(f, ostart, &view, "start");
    if (!start) return NULL;
    Search s;
    word g[W];
    Outcome o = {.g = g};
    PyObject *out = NULL;
    if (search_init(&s, f, base, active) < 0) {
        PyErr_NoMemory();
        goto done;
    }
    s.hash_mask = collide ? 0 : ~(uint64_t)0;
    if (run_search(&s, start, accept, tick, &o) < 0) goto done;
    {
        PyObject *members = o.status == 1 ? members_of(g, k) : PyList_New(0);
        PyObject *pos = bytes_of(s.pos.data, s.pos.len * sizeof(double));
        PyObject *par = bytes_of(s.parent.data, s.parent.len * sizeof(int64_t));
        if (!members || !pos || !par) {
            Py_XDECREF(members);
            Py_XDECREF(pos);
            Py_XDECREF(par);
            goto done;
        }
        out = Py_BuildValue("{s:i,s:L,s:L,s:L,s:i,s:N,s:N,s:N,s:O}", "status", o.status,
                            "expanded", (long long)o.expanded, "seen", (long long)s.parent.len,
                            "node", (long long)o.node, "e", o.e, "members", members, "positions",
                            pos, "parents", par, "rejected", o.rejected ? Py_True : Py_False);
    }
done:
    search_free(&s);
    PyBuffer_Release(&view);
    return out;
}

/* The path of search s from the start to node, as bytes of (n, k, D) offsets with the moves of
 * one group along one direction in a row merged into one; *moves: the moves before merging. */
static PyObject *merged_path(Search *s, int64_t node, Py_ssize_t *moves) {
    int kd = s->k * s->D;
    const double *pos = s->pos.data;
    const int64_t *parent = s->parent.data;
    Py_ssize_t n = 0;
    for (int64_t q = node; q >= 0; q = parent[q]) n++;
    int64_t *chain = malloc(n * sizeof(int64_t));
    double *out = malloc((size_t)n * kd * sizeof(double));
    if (!chain || !out) {
        free(chain);
        free(out);
        return PyErr_NoMemory();
    }
    Py_ssize_t t = n;
    for (int64_t q = node; q >= 0; q = parent[q]) chain[--t] = q;
    Py_ssize_t m = 0; /* configurations written */
    for (t = 0; t < n; t++) {
        const double *c = pos + chain[t] * kd;
        int same = m >= 2;
        for (int x = 0; same && x < kd; x++) { /* the sign of this move and of the last one */
            double now = c[x] - out[(m - 1) * kd + x], last = out[(m - 1) * kd + x] - out[(m - 2) * kd + x];
            same = (now > 0) == (last > 0) && (now < 0) == (last < 0);
        }
        if (!same) m++;
        memcpy(out + (m - 1) * kd, c, kd * sizeof(double));
    }
    *moves = n - 1;
    PyObject *b = bytes_of(out, (size_t)m * kd * sizeof(double));
    free(chain);
    free(out);
    return b;
}

static double now_seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct {
    Py_ssize_t parent; /* the record of the node it came from (-1: the whole assembly) */
    int base;
} Item;

static PyObject *frame_disassemble(Frame *f, PyObject *args, PyObject *kw) {
    static char *names[] = {"base", "start", "allowed", "tick", "go", "limit", NULL};
    int base;
    Py_ssize_t limit;
    PyObject *ostart, *allowed, *tick, *go;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "iOOOOn", names, &base, &ostart, &allowed, &tick,
                                     &go, &limit))
        return NULL;
    int W = f->W, k = f->k, kd = f->k * f->D;
    if (base < 0 || base >= k) {
        PyErr_SetString(PyExc_ValueError, "bad base");
        return NULL;
    }
    PyObject *fast = PySequence_Fast(allowed, "allowed");
    if (!fast) return NULL;
    Py_ssize_t na = PySequence_Fast_GET_SIZE(fast);
    word *allow = calloc((size_t)(na + 1) * W, sizeof(word));
    Py_buffer view;
    view.obj = NULL;
    const double *start = NULL;
    Vec items = {NULL, 0, 0, sizeof(Item)}, masks = {NULL, 0, 0, sizeof(word)};
    Vec starts = {NULL, 0, 0, sizeof(double)};
    PyObject *records = PyList_New(0), *out = NULL;
    word g[W], child[W];
    if (!allow || !records) {
        PyErr_NoMemory();
        goto done;
    }
    for (Py_ssize_t t = 0; t < na; t++)
        if (mask_from(PySequence_Fast_GET_ITEM(fast, t), k, W, allow + t * W, "allowed") < 0)
            goto done;
    if (!(start = config_of(f, ostart, &view, "start"))) goto done;
    if (vec_reserve(&items, 1) < 0 || vec_reserve(&masks, W) < 0 || vec_reserve(&starts, kd) < 0) {
        PyErr_NoMemory();
        goto done;
    }
    ((Item *)items.data)[0] = (Item){-1, base};
    memset(masks.data, 0, W * sizeof(word));
    for (int i = 0; i < k; i++) setbit(masks.data, i);
    memcpy(starts.data, start, kd * sizeof(double));
    items.len = 1;
    int stop = 0; /* a group proved stuck, or the budget gone: the rest are left */
    while (items.len > 0) {
        size_t top = --items.len;
        Item it = ((Item *)items.data)[top];
        word mask[W];
        memcpy(mask, (word *)masks.data + top * W, W * sizeof(word));
        double *at = malloc(kd * sizeof(double));
        if (!at) {
            PyErr_NoMemory();
            goto done;
        }
        memcpy(at, (double *)starts.data + top * kd, kd * sizeof(double));
        PyObject *parts = members_of(mask, k), *rec = NULL;
        if (!parts) {
            free(at);
            goto done;
        }
        if (!stop && it.parent >= 0) {
            PyObject *r = PyObject_CallNoArgs(go);
            int ok = r ? PyObject_IsTrue(r) : -1;
            Py_XDECREF(r);
            if (ok < 0) {
                free(at);
                Py_DECREF(parts);
                goto done;
            }
            stop = !ok;
        }
        if (stop) {
            rec = Py_BuildValue("(nNiiOnOiLLOd)", it.parent, parts, it.base, 3, Py_None,
                                (Py_ssize_t)0, Py_None, -1, 0LL, 0LL, Py_None, 0.0);
        } else {
            Search s;
            Outcome o = {.g = g};
            double t0 = now_seconds();
            if (search_init(&s, f, it.base, mask) < 0) {
                PyErr_NoMemory();
            } else if (run_search(&s, at, Py_None, tick, &o) == 0) {
                Py_ssize_t moves = 0;
                long long seen = (long long)s.parent.len;
                PyObject *path = Py_None, *members = Py_None, *states = Py_None;
                Py_INCREF(Py_None);
                Py_INCREF(Py_None);
                Py_INCREF(Py_None);
                long long frontier = 0;
                int ok = 1;
                if (o.status == 1) {
                    Py_DECREF(path);
                    Py_DECREF(members);
                    path = merged_path(&s, o.node, &moves);
                    members = members_of(g, k);
                    frontier = seen - o.node - 1;
                    ok = path && members;
                    /* the groups, the base's first: the others' search starts where this one
                       ends; pushed last first */
                    const double *end = (const double *)s.pos.data + o.node * kd;
                    for (int side = 1; ok && side >= 0; side--) {
                        for (int w = 0; w < W; w++) child[w] = side ? (mask[w] & g[w]) : (mask[w] & ~g[w]);
                        if (popcount(child, W) < 2) continue;
                        int kept = 0;
                        for (Py_ssize_t t = 0; t < na && !kept; t++) {
                            kept = 1;
                            for (int w = 0; w < W; w++)
                                if (child[w] & ~allow[t * W + w]) kept = 0;
                        }
                        if (kept) continue; /* the file lets these parts stay together */
                        int cb = bit(child, it.base) ? it.base : -1;
                        for (int i = 0; cb < 0 && i < k; i++)
                            if (bit(child, i)) cb = i;
                        size_t n = items.len;
                        if (vec_reserve(&items, n + 1) < 0 || vec_reserve(&masks, (n + 1) * W) < 0 ||
                            vec_reserve(&starts, (n + 1) * kd) < 0) {
                            PyErr_NoMemory();
                            ok = 0;
                            break;
                        }
                        ((Item *)items.data)[n] = (Item){PyList_GET_SIZE(records), cb};
                        memcpy((word *)masks.data + n * W, child, W * sizeof(word));
                        memcpy((double *)starts.data + n * kd, end, kd * sizeof(double));
                        items.len = n + 1;
                    }
                } else {
                    stop = 1;
                    if (o.status == 2) frontier = seen - o.expanded;
                    if (o.status == 0 && (Py_ssize_t)seen <= limit) {
                        Py_DECREF(states);
                        states = bytes_of(s.pos.data, s.pos.len * sizeof(double));
                        ok = states != NULL;
                    }
                }
                if (ok)
                    rec = Py_BuildValue("(nOiiOnOiLLOd)", it.parent, parts, it.base, o.status,
                                        path, moves, members, o.e, (long long)o.expanded, frontier,
                                        states, now_seconds() - t0);
                Py_XDECREF(path);
                Py_XDECREF(members);
                Py_XDECREF(states);
                Py_DECREF(parts);
            } else {
                Py_DECREF(parts);
            }
            search_free(&s);
        }
        free(at);
        if (!rec || PyList_Append(records, rec) < 0) {
            Py_XDECREF(rec);
            goto done;
        }
        Py_DECREF(rec);
    }
    out = records;
    records = NULL;
done:
    Py_DECREF(fast);
    free(allow);
    vec_free(&items);
    vec_free(&masks);
    vec_free(&starts);
    Py_XDECREF(records);
    if (view.obj) PyBuffer_Release(&view);
    return out;
}

static PyObject *frame_distances(Frame *f, PyObject *arg) {
    Py_buffer view;
    const double *P = config_of(f, arg, &view, "positions");
    if (!P) return NULL;
    PyObject *out = NULL;
    double *dist = malloc((f->npairs * f->ndir + 1) * sizeof(double));
    if (!dist) {
        PyErr_NoMemory();
    } else {
        int D = f->D, ok = 1;
        for (Py_ssize_t p = 0; p < f->npairs && ok; p++) {
            double y[3];
            for (int c = 0; c < D; c++) y[c] = P[f->pi[p] * D + c] - P[f->pj[p] * D + c];
            ok = pair_distances(f, p, y, dist + p * f->ndir) == 0;
        }
        out = ok ? bytes_of(dist, f->npairs * f->ndir * sizeof(double)) : PyErr_NoMemory();
        free(dist);
    }
    PyBuffer_Release(&view);
    return out;
}

static PyMethodDef frame_methods[] = {
    {"search", (PyCFunction)(void (*)(void))frame_search, METH_VARARGS | METH_KEYWORDS,
     "search(base, start, accept, tick, parts=None, collide=False) -> dict: the breadth-first "
     "group-move search of the parts (None: all) from start (see the module; collide: every "
     "configuration gets one hash, to test that they are told apart)."},
    {"disassemble", (PyCFunction)(void (*)(void))frame_disassemble, METH_VARARGS | METH_KEYWORDS,
     "disassemble(base, start, allowed, tick, go, limit) -> list: the complete disassembly, one "
     "record per subassembly in the order searched (see the module)."},
    {"distances", (PyCFunction)frame_distances, METH_O,
     "distances(positions) -> bytes: every pair's free distance along +x, -x, +y, ... at one "
     "configuration (pairs x 2 D doubles)."},
    {NULL, NULL, 0, NULL}};

static PyTypeObject FrameType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "assemblyplan.planners.movekernel.Frame",
    .tp_basicsize = sizeof(Frame),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Frame(k, D, exact, eps, key_step, small_steps, lo, hi, pi, pj, pstart, pcount): "
              "the obstacle boxes of an assembly by pair, searched (see the module).",
    .tp_new = frame_new,
    .tp_dealloc = (destructor)frame_dealloc,
    .tp_methods = frame_methods,
};

/* ---------------------------------------------------------------------------------------- */
/* the module */

static PyObject *py_groups(PyObject *self, PyObject *args) {
    (void)self;
    Search s;
    memset(&s, 0, sizeof(s));
    PyObject *opush;
    if (!PyArg_ParseTuple(args, "iiO", &s.k, &s.base, &opush)) return NULL;
    if (s.k < 1 || s.base < 0 || s.base >= s.k) {
        PyErr_SetString(PyExc_ValueError, "bad sizes");
        return NULL;
    }
    s.W = (s.k + 63) / 64;
    Py_buffer view;
    if (get_buffer(opush, &view, (Py_ssize_t)s.k * s.W, 8, "push") < 0) return NULL;
    PyObject *out = NULL;
    s.closures = malloc((size_t)s.k * s.W * sizeof(word));
    s.active = calloc(s.W, sizeof(word));
    if (!s.closures || !s.active) {
        PyErr_NoMemory();
    } else {
        for (int i = 0; i < s.k; i++) setbit(s.active, i);
        Py_ssize_t ng = groups_of(&s, view.buf);
        if (ng < 0) PyErr_NoMemory();
        else out = bytes_of(s.groups, (size_t)ng * s.W * sizeof(word));
    }
    search_free(&s);
    PyBuffer_Release(&view);
    return out;
}

static PyMethodDef methods[] = {
    {"groups", py_groups, METH_VARARGS,
     "groups(k, base, push) -> bytes: the groups that can move (W = ceil(k / 64) words each, "
     "smallest first) from each part's push mask (k x W words)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "movekernel", "The compiled group-move search (see planners/moves.py).",
    -1, methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit_movekernel(void) {
    if (PyType_Ready(&FrameType) < 0) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (!m) return NULL;
    Py_INCREF(&FrameType);
    if (PyModule_AddObject(m, "Frame", (PyObject *)&FrameType) < 0) {
        Py_DECREF(&FrameType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
