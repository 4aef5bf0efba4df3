/* cfg.c: YAML configuration documents as a tree of nodes with file and line, through
 * libyaml's event parser. Owns the node tree, the include chain and the used-key marks.
 *
 * libyaml is a well-kept Debian package (libyaml-0-2) and gives exact marks for every
 * event; the schema layer (typed getters, unit-suffix rule, unused-key check) is ours
 * because libcyaml's schema errors do not carry the line of the offending key. */
#include "owt/cfg.h"
#include "owt/paths.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <yaml.h>

/* Nesting and include limits: inputs are bounded so that a hostile file cannot exhaust the
 * stack (the builder is iterative, but includes recurse) or loop forever. */
#define CFG_MAX_DEPTH 64
#define CFG_MAX_INCLUDE_DEPTH 8

struct owt_cfg_node {
    enum owt_cfg_kind kind;
    int line;
    const char *file; /* borrowed from the document's file list */
    char *text;       /* scalar value */
    char **keys;      /* map keys (kind MAP) */
    int *key_lines;
    struct owt_cfg_node **kids; /* map values or seq items */
    size_t n, cap;
    int used;     /* mutable through const pointers: lookups mark usage */
    char *origin; /* set by owt_cfg_set(): "--set key=value", named in errors */
};

struct owt_cfg {
    struct owt_cfg_node *root;
    char **files;
    size_t n_files, cap_files;
    /* includes: the directories a file may be included from (resolved), and the chain of
     * files being parsed (resolved), for loops */
    char *roots[3];
    const char *chain[CFG_MAX_INCLUDE_DEPTH + 1];
    char *chain_real[CFG_MAX_INCLUDE_DEPTH + 1];
};

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

static void node_free(struct owt_cfg_node *n)
{
    if (!n)
        return;
    for (size_t i = 0; i < n->n; i++) {
        node_free(n->kids[i]);
        if (n->keys)
            free(n->keys[i]);
    }
    free(n->kids);
    free(n->keys);
    free(n->key_lines);
    free(n->text);
    free(n->origin);
    free(n);
}

void owt_cfg_free(struct owt_cfg **c)
{
    if (!c || !*c)
        return;
    node_free((*c)->root);
    for (size_t i = 0; i < (*c)->n_files; i++)
        free((*c)->files[i]);
    free((*c)->files);
    for (int i = 0; i < 3; i++)
        free((*c)->roots[i]);
    for (int i = 0; i <= CFG_MAX_INCLUDE_DEPTH; i++)
        free((*c)->chain_real[i]);
    free(*c);
    *c = NULL;
}

static const char *doc_add_file(struct owt_cfg *c, const char *name)
{
    if (c->n_files == c->cap_files) {
        size_t cap = c->cap_files ? 2 * c->cap_files : 4;
        char **f = realloc(c->files, cap * sizeof *f);
        if (!f)
            return NULL;
        c->files = f;
        c->cap_files = cap;
    }
    char *s = dup_str(name);
    if (!s)
        return NULL;
    c->files[c->n_files++] = s;
    return s;
}

static struct owt_cfg_node *node_new(enum owt_cfg_kind kind, const char *file, int line)
{
    struct owt_cfg_node *n = calloc(1, sizeof *n);
    if (!n)
        return NULL;
    n->kind = kind;
    n->file = file;
    n->line = line;
    return n;
}

static int node_append(struct owt_cfg_node *parent, char *key, int key_line,
                       struct owt_cfg_node *kid)
{
    if (parent->n == parent->cap) {
        size_t cap = parent->cap ? 2 * parent->cap : 4;
        struct owt_cfg_node **k = realloc(parent->kids, cap * sizeof(struct owt_cfg_node *));
        if (!k)
            return OWT_E_NOMEM;
        parent->kids = k;
        if (parent->kind == OWT_CFG_MAP) {
            char **ks = realloc(parent->keys, cap * sizeof *ks);
            if (!ks)
                return OWT_E_NOMEM;
            parent->keys = ks;
            int *kl = realloc(parent->key_lines, cap * sizeof *kl);
            if (!kl)
                return OWT_E_NOMEM;
            parent->key_lines = kl;
        }
        parent->cap = cap;
    }
    if (parent->kind == OWT_CFG_MAP) {
        parent->keys[parent->n] = key;
        parent->key_lines[parent->n] = key_line;
    }
    parent->kids[parent->n++] = kid;
    return 0;
}

static int parse_text(struct owt_cfg *doc, const char *text, size_t len, const char *file,
                      const char *base_dir, int include_depth, struct owt_cfg_node **out,
                      struct owt_diag *d);

/* Directory part of path ("" for a bare name), into buf. */
static void dir_of(const char *path, char *buf, size_t size)
{
    const char *slash = strrchr(path, '/');
    if (!slash) {
        snprintf(buf, size, "%s", "");
        return;
    }
    size_t n = (size_t)(slash - path) + 1;
    if (n >= size)
        n = size - 1;
    memcpy(buf, path, n);
    buf[n] = '\0';
}

static int read_file(const char *path, char **text, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -errno;
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        return -EISDIR;
    }
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    if (!buf) {
        fclose(f);
        return OWT_E_NOMEM;
    }
    for (;;) {
        if (n == cap) {
            if (cap > (64u << 20)) { /* configuration files are small; refuse a huge one */
                free(buf);
                fclose(f);
                return -EFBIG;
            }
            char *b = realloc(buf, cap * 2);
            if (!b) {
                free(buf);
                fclose(f);
                return OWT_E_NOMEM;
            }
            buf = b;
            cap *= 2;
        }
        size_t r = fread(buf + n, 1, cap - n, f);
        n += r;
        if (r == 0)
            break;
    }
    int err = ferror(f) ? -EIO : 0;
    fclose(f);
    if (err) {
        free(buf);
        return err;
    }
    *text = buf;
    *len = n;
    return 0;
}

const char *owt_cfg_quote(const char *s, char *buf, size_t size)
{
    if (!size)
        return buf;
    size_t o = 0, max = size - 1 < 40 ? size - 1 : 40;
    const char *p = s ? s : "";
    for (; *p && o < max; p++)
        buf[o++] = (*p >= 0x20 && *p < 0x7f) ? *p : '?';
    if (*p && size > 4 && o >= 3)
        memcpy(buf + o - 3, "...", 3);
    buf[o] = '\0';
    return buf;
}

/* The directories includes may come from, resolved: the top file's, the configured root
 * ($OWT_CONFIG_ROOT, else the project's config/ folder as owt_data_find() finds it: the source
 * tree's or the installed share/owt-hil/config, so an installed paper case may include
 * ../turbine.yaml). No path is compiled in. */
static void set_roots(struct owt_cfg *doc, const char *top_dir)
{
    doc->roots[0] = realpath(top_dir[0] ? top_dir : ".", NULL);
    const char *env = getenv("OWT_CONFIG_ROOT");
    char found[4096];
    const char *root = env && *env ? env : NULL;
    if (!root && owt_data_find("config/default.yaml", found, sizeof found) == 0) {
        char *slash = strrchr(found, '/');
        if (slash) {
            *slash = '\0';
            root = found;
        } else {
            root = ".";
        }
    }
    doc->roots[1] = root ? realpath(root, NULL) : NULL;
    /* the nearest folder named config/ above the top file: a project tree's own configuration
     * (config/paper/paper.yaml including ../turbine.yaml) whatever the working directory */
    doc->roots[2] = NULL;
    if (doc->roots[0]) {
        char *c = strdup(doc->roots[0]);
        for (char *slash; c && (slash = strrchr(c, '/')) && slash != c; *slash = '\0')
            if (!strcmp(slash, "/config"))
                break;
        if (c && strcmp(c, "/") && strlen(c) >= 7 && !strcmp(c + strlen(c) - 7, "/config"))
            doc->roots[2] = c;
        else
            free(c);
    }
}

static int below(const char *real, const char *root)
{
    if (!root)
        return 0;
    size_t n = strlen(root);
    if (n == 1 && root[0] == '/')
        return 1;
    return !strncmp(real, root, n) && real[n] == '/';
}

/* Resolve an include named val in a file of directory base_dir (at include depth depth)
 * into *real (malloc'ed). Errors name the including file and line, never the contents. */
static int resolve_include(struct owt_cfg *doc, const char *base_dir, const char *val, int depth,
                           char **real, const char *file, int line, struct owt_diag *d)
{
    char q[48], path[2048];
    *real = NULL;
    owt_cfg_quote(val, q, sizeof q);
    if (!val[0])
        return owt_diag_set(d, OWT_E_CONFIG, file, line, "empty !include path");
    int w = val[0] == '/' ? snprintf(path, sizeof path, "%s", val)
                          : snprintf(path, sizeof path, "%s%s", base_dir, val);
    if (w < 0 || (size_t)w >= sizeof path)
        return owt_diag_set(d, OWT_E_CONFIG, file, line, "!include path too long");
    char *r = realpath(path, NULL);
    if (!r) {
        int err = errno;
        return owt_diag_set(d, OWT_E_CONFIG, file, line, "!include '%s': %s", q, strerror(err));
    }
    if (!below(r, doc->roots[0]) && !below(r, doc->roots[1]) && !below(r, doc->roots[2])) {
        free(r);
        return owt_diag_set(d, OWT_E_CONFIG, file, line,
                            "!include '%s' is outside the configuration's directory (includes "
                            "must stay below it or below $OWT_CONFIG_ROOT)",
                            q);
    }
    for (int i = 0; i <= depth; i++)
        if (doc->chain_real[i] && !strcmp(doc->chain_real[i], r)) {
            free(r);
            return owt_diag_set(d, OWT_E_CONFIG, file, line,
                                "include loop: '%s' is already being read (from %s)", q,
                                doc->chain[i] ? doc->chain[i] : "the top file");
        }
    *real = r;
    return 0;
}

/* Parse path at include depth include_depth; real is its resolved path (taken over). */
static int load_file(struct owt_cfg *doc, const char *path, char *real, int include_depth,
                     struct owt_cfg_node **out, struct owt_diag *d)
{
    free(doc->chain_real[include_depth]);
    doc->chain_real[include_depth] = real;
    doc->chain[include_depth] = NULL;
    char *text = NULL;
    size_t len = 0;
    int rc = read_file(path, &text, &len);
    if (rc < 0)
        return owt_diag_set(d, rc, path, 0, "cannot read: %s", owt_strerror(rc));
    const char *file = doc_add_file(doc, path);
    if (!file) {
        free(text);
        return OWT_E_NOMEM;
    }
    doc->chain[include_depth] = file;
    char dir[1024];
    dir_of(path, dir, sizeof dir);
    rc = parse_text(doc, text, len, file, dir, include_depth, out, d);
    free(text);
    return rc;
}

struct frame_ {
    struct owt_cfg_node *node;
    char *pending_key; /* map: key waiting for its value */
    int pending_line;
};

static int parse_text(struct owt_cfg *doc, const char *text, size_t len, const char *file,
                      const char *base_dir, int include_depth, struct owt_cfg_node **out,
                      struct owt_diag *d)
{
    yaml_parser_t p;
    yaml_event_t ev;
    struct frame_ stack[CFG_MAX_DEPTH];
    int depth = 0, rc = 0, done = 0, docs = 0;
    struct owt_cfg_node *root = NULL;

    *out = NULL;
    if (!yaml_parser_initialize(&p))
        return OWT_E_NOMEM;
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);

    while (!done) {
        if (!yaml_parser_parse(&p, &ev)) {
            int line = (int)p.problem_mark.line + 1;
            rc = owt_diag_set(d, OWT_E_CONFIG, file, line, "YAML syntax: %s%s%s",
                              p.problem ? p.problem : "error", p.context ? " " : "",
                              p.context ? p.context : "");
            break;
        }
        int line = (int)ev.start_mark.line + 1;
        struct owt_cfg_node *made = NULL;
        switch (ev.type) {
        case YAML_STREAM_END_EVENT:
            done = 1;
            break;
        case YAML_DOCUMENT_START_EVENT:
            if (++docs > 1)
                rc = owt_diag_set(d, OWT_E_CONFIG, file, line, "more than one YAML document");
            break;
        case YAML_ALIAS_EVENT:
            rc = owt_diag_set(d, OWT_E_CONFIG, file, line, "YAML aliases are not supported");
            break;
        case YAML_SCALAR_EVENT: {
            const char *val = (const char *)ev.data.scalar.value;
            const char *tag = (const char *)ev.data.scalar.tag;
            if (depth > 0 && stack[depth - 1].node->kind == OWT_CFG_MAP &&
                !stack[depth - 1].pending_key) {
                /* a key */
                if (tag) {
                    rc = owt_diag_set(d, OWT_E_CONFIG, file, line, "tagged mapping key");
                    break;
                }
                struct owt_cfg_node *m = stack[depth - 1].node;
                char q[48];
                for (size_t i = 0; i < m->n; i++)
                    if (!strcmp(m->keys[i], val)) {
                        rc = owt_diag_set(d, OWT_E_CONFIG, file, line,
                                          "duplicate key '%s' (first at line %d)",
                                          owt_cfg_quote(val, q, sizeof q), m->key_lines[i]);
                        break;
                    }
                if (rc)
                    break;
                stack[depth - 1].pending_key = dup_str(val);
                stack[depth - 1].pending_line = line;
                if (!stack[depth - 1].pending_key)
                    rc = OWT_E_NOMEM;
                break;
            }
            if (tag && !strcmp(tag, "!include")) {
                if (include_depth >= CFG_MAX_INCLUDE_DEPTH) {
                    rc = owt_diag_set(d, OWT_E_CONFIG, file, line, "includes nested too deeply");
                    break;
                }
                char *real = NULL;
                if ((rc = resolve_include(doc, base_dir, val, include_depth, &real, file, line, d)))
                    break;
                char path[2048], q[48];
                snprintf(path, sizeof path, "%s%s", val[0] == '/' ? "" : base_dir, val);
                struct owt_diag sub;
                memset(&sub, 0, sizeof sub);
                rc = load_file(doc, path, real, include_depth + 1, &made, &sub);
                if (rc) {
                    if (sub.line > 0) {
                        if (d)
                            *d = sub;
                    } else {
                        owt_diag_set(d, OWT_E_CONFIG, file, line, "!include '%s': %s",
                                     owt_cfg_quote(val, q, sizeof q), sub.msg);
                    }
                    rc = OWT_E_CONFIG;
                }
                break;
            }
            if (tag && strcmp(tag, "tag:yaml.org,2002:str") != 0) {
                char q[48];
                rc = owt_diag_set(d, OWT_E_CONFIG, file, line, "unsupported tag '%s'",
                                  owt_cfg_quote(tag, q, sizeof q));
                break;
            }
            made = node_new(OWT_CFG_SCALAR, file, line);
            if (!made || !(made->text = dup_str(val)))
                rc = OWT_E_NOMEM;
            break;
        }
        case YAML_SEQUENCE_START_EVENT:
        case YAML_MAPPING_START_EVENT:
            if (depth > 0 && stack[depth - 1].node->kind == OWT_CFG_MAP &&
                !stack[depth - 1].pending_key) {
                rc = owt_diag_set(d, OWT_E_CONFIG, file, line,
                                  "complex mapping keys are not supported");
                break;
            }
            if (depth == CFG_MAX_DEPTH) {
                rc = owt_diag_set(d, OWT_E_CONFIG, file, line, "nesting deeper than %d",
                                  CFG_MAX_DEPTH);
                break;
            }
            stack[depth].node = node_new(
                ev.type == YAML_MAPPING_START_EVENT ? OWT_CFG_MAP : OWT_CFG_SEQ, file, line);
            stack[depth].pending_key = NULL;
            stack[depth].pending_line = 0;
            if (!stack[depth].node) {
                rc = OWT_E_NOMEM;
                break;
            }
            depth++;
            break;
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT:
            if (depth == 0) { /* libyaml balances its events; never read below the stack */
                rc = owt_diag_set(d, OWT_E_CONFIG, file, line, "unbalanced end of a collection");
                break;
            }
            made = stack[--depth].node;
            break;
        default:
            break;
        }
        if (!rc && made) {
            if (depth == 0) {
                root = made;
            } else {
                struct frame_ *fr = &stack[depth - 1];
                rc = node_append(fr->node, fr->pending_key, fr->pending_line, made);
                if (rc) {
                    node_free(made);
                } else {
                    fr->pending_key = NULL;
                }
            }
        } else if (rc && made) {
            node_free(made);
        }
        yaml_event_delete(&ev);
        if (rc)
            break;
    }
    yaml_parser_delete(&p);
    while (depth > 0) {
        depth--;
        free(stack[depth].pending_key);
        node_free(stack[depth].node); /* not yet attached to its parent */
    }
    if (rc) {
        node_free(root);
        return rc;
    }
    if (!root) /* empty document: an empty mapping */
        root = node_new(OWT_CFG_MAP, file, 1);
    if (!root)
        return OWT_E_NOMEM;
    *out = root;
    return 0;
}

int owt_cfg_load(const char *path, struct owt_cfg **out, struct owt_diag *d)
{
    *out = NULL;
    struct owt_cfg *c = calloc(1, sizeof *c);
    if (!c)
        return OWT_E_NOMEM;
    char dir[1024];
    dir_of(path, dir, sizeof dir);
    set_roots(c, dir);
    int rc = load_file(c, path, realpath(path, NULL), 0, &c->root, d);
    if (rc) {
        owt_cfg_free(&c);
        return rc < 0 && rc > -4096 ? rc : OWT_E_CONFIG;
    }
    *out = c;
    return 0;
}

int owt_cfg_parse(const char *text, size_t len, const char *name, struct owt_cfg **out,
                  struct owt_diag *d)
{
    *out = NULL;
    struct owt_cfg *c = calloc(1, sizeof *c);
    if (!c)
        return OWT_E_NOMEM;
    const char *file = doc_add_file(c, name ? name : "<string>");
    set_roots(c, "");
    int rc = file ? parse_text(c, text, len, file, "", 0, &c->root, d) : OWT_E_NOMEM;
    if (rc) {
        owt_cfg_free(&c);
        return rc;
    }
    *out = c;
    return 0;
}

const struct owt_cfg_node *owt_cfg_root(const struct owt_cfg *c)
{
    return c ? c->root : NULL;
}

static struct owt_cfg_node *child1(const struct owt_cfg_node *map, const char *key, size_t keylen)
{
    if (!map || map->kind != OWT_CFG_MAP)
        return NULL;
    for (size_t i = 0; i < map->n; i++)
        if (strlen(map->keys[i]) == keylen && !memcmp(map->keys[i], key, keylen))
            return map->kids[i];
    return NULL;
}

const struct owt_cfg_node *owt_cfg_child(const struct owt_cfg_node *map, const char *key)
{
    const struct owt_cfg_node *n = map;
    const char *p = key;
    while (n && *p) {
        const char *dot = strchr(p, '.');
        size_t len = dot ? (size_t)(dot - p) : strlen(p);
        struct owt_cfg_node *k = child1(n, p, len);
        if (!k)
            return NULL;
        k->used = 1;
        n = k;
        p = dot ? dot + 1 : p + len;
    }
    return n == map ? NULL : n;
}

enum owt_cfg_kind owt_cfg_kind(const struct owt_cfg_node *n)
{
    return n ? n->kind : 0;
}
size_t owt_cfg_len(const struct owt_cfg_node *n)
{
    return n && n->kind != OWT_CFG_SCALAR ? n->n : 0;
}
int owt_cfg_line(const struct owt_cfg_node *n)
{
    return n ? (n->origin ? 0 : n->line) : 0;
}
const char *owt_cfg_file(const struct owt_cfg_node *n)
{
    return n ? (n->origin ? n->origin : n->file) : "<none>";
}

const struct owt_cfg_node *owt_cfg_item(const struct owt_cfg_node *n, size_t i)
{
    if (!n || n->kind == OWT_CFG_SCALAR || i >= n->n)
        return NULL;
    ((struct owt_cfg_node *)n->kids[i])->used = 1;
    return n->kids[i];
}

const char *owt_cfg_key_at(const struct owt_cfg_node *map, size_t i)
{
    return map && map->kind == OWT_CFG_MAP && i < map->n ? map->keys[i] : NULL;
}

const char *owt_cfg_scalar(const struct owt_cfg_node *n)
{
    return n && n->kind == OWT_CFG_SCALAR ? n->text : NULL;
}

void owt_cfg_mark_used(const struct owt_cfg_node *n)
{
    if (!n)
        return;
    ((struct owt_cfg_node *)n)->used = 1;
    for (size_t i = 0; i < n->n; i++)
        owt_cfg_mark_used(n->kids[i]);
}

int owt_cfg_error(const struct owt_cfg_node *n, struct owt_diag *d, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return owt_diag_set(d, OWT_E_CONFIG, owt_cfg_file(n), owt_cfg_line(n), "%s", msg);
}

/* Unit suffixes accepted on numeric keys (STYLE 5.7), longest first where one ends another. */
static const char *const unit_suffixes[] = {
    "_m",    "_s",     "_ms",     "_us",     "_ns",    "_Hz",    "_kg",    "_N",     "_Nm",
    "_Pa",   "_kPa",   "_W",      "_J",      "_rad",   "_deg",   "_radps", "_degps", "_rpm",
    "_mps",  "_mps2",  "_radps2", "_kgpm",   "_kgpm3", "_kgm2",  "_Npm",   "_Npm2",  "_Npm3",
    "_Nspm", "_Nspm2", "_Nsm",    "_Nmprad", "_Nm2",   "_m2",    "_m3",    "_m4",    "_K",
    "_V",    "_A",     "_bit",    "_bits",   "_bytes", "_ratio", "_frac",  "_coef",  "_count",
    "_n",    "_seed",  "_index",  "_id",     "_exp",   "_pct",   "_dB",    "_ticks", "_per_s",
    "_gain", "_kbps",  "_prio",   NULL,
};

int owt_cfg_key_has_unit(const char *key)
{
    if (!key)
        return 0;
    size_t kl = strlen(key);
    for (const char *const *s = unit_suffixes; *s; s++) {
        size_t sl = strlen(*s);
        if (kl > sl && !strcmp(key + kl - sl, *s))
            return 1;
    }
    return 0;
}

/* Last path component of a dotted key. */
static const char *last_key(const char *key)
{
    const char *dot = strrchr(key, '.');
    return dot ? dot + 1 : key;
}

static int get_scalar(const struct owt_cfg_node *map, const char *key, int required, int numeric,
                      const struct owt_cfg_node **node, struct owt_diag *d)
{
    /* the error codes are returned as constants, not through owt_diag_set(), so that a
     * caller's analysis (clang-tidy, one file at a time) sees *node set whenever 0 is returned */
    *node = NULL;
    if (numeric && !owt_cfg_key_has_unit(last_key(key))) {
        owt_diag_set(d, OWT_E_UNIT, owt_cfg_file(map), owt_cfg_line(map),
                     "key '%s' has no unit suffix (e.g. _m, _s, _Hz, _ratio)", key);
        return OWT_E_UNIT;
    }
    const struct owt_cfg_node *n = owt_cfg_child(map, key);
    if (!n) {
        if (!required)
            return 1;
        owt_cfg_error(map, d, "missing key '%s'", key);
        return OWT_E_CONFIG;
    }
    if (n->kind != OWT_CFG_SCALAR) {
        owt_cfg_error(n, d, "'%s' must be a single value", key);
        return OWT_E_CONFIG;
    }
    *node = n;
    return 0;
}

static int parse_double(const struct owt_cfg_node *n, const char *key, double *v,
                        struct owt_diag *d)
{
    char *end;
    errno = 0;
    *v = strtod(n->text, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    char q[48];
    if (end == n->text || *end != '\0' || errno == ERANGE || !isfinite(*v))
        return owt_cfg_error(n, d, "'%s': '%s' is not a finite number", key,
                             owt_cfg_quote(n->text, q, sizeof q));
    return 0;
}

int owt_cfg_get_double(const struct owt_cfg_node *map, const char *key, int required, double def,
                       double lo, double hi, double *out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = get_scalar(map, key, required, 1, &n, d);
    if (rc < 0)
        return rc;
    if (rc > 0) {
        *out = def;
        return 0;
    }
    double v;
    if ((rc = parse_double(n, key, &v, d)))
        return rc;
    if (v < lo || v > hi)
        return owt_cfg_error(n, d, "'%s' = %g is outside [%g, %g]", key, v, lo, hi);
    *out = v;
    return 0;
}

int owt_cfg_get_int(const struct owt_cfg_node *map, const char *key, int required, int64_t def,
                    int64_t lo, int64_t hi, int64_t *out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = get_scalar(map, key, required, 1, &n, d);
    if (rc < 0)
        return rc;
    if (rc > 0) {
        *out = def;
        return 0;
    }
    char *end;
    errno = 0;
    long long v = strtoll(n->text, &end, 0);
    char q[48];
    if (end == n->text || *end != '\0' || errno == ERANGE)
        return owt_cfg_error(n, d, "'%s': '%s' is not an integer", key,
                             owt_cfg_quote(n->text, q, sizeof q));
    if (v < lo || v > hi)
        return owt_cfg_error(n, d, "'%s' = %lld is outside [%lld, %lld]", key, v, (long long)lo,
                             (long long)hi);
    *out = v;
    return 0;
}

int owt_cfg_get_bool(const struct owt_cfg_node *map, const char *key, int required, int def,
                     int *out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = get_scalar(map, key, required, 0, &n, d);
    if (rc < 0)
        return rc;
    if (rc > 0) {
        *out = def;
        return 0;
    }
    static const char *const yes[] = {"true", "yes", "on", "1", NULL};
    static const char *const no[] = {"false", "no", "off", "0", NULL};
    for (int i = 0; yes[i]; i++) {
        if (!strcmp(n->text, yes[i])) {
            *out = 1;
            return 0;
        }
        if (!strcmp(n->text, no[i])) {
            *out = 0;
            return 0;
        }
    }
    char q[48];
    return owt_cfg_error(n, d, "'%s': '%s' is not a boolean (true/false)", key,
                         owt_cfg_quote(n->text, q, sizeof q));
}

int owt_cfg_get_string(const struct owt_cfg_node *map, const char *key, int required,
                       const char *def, const char **out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = get_scalar(map, key, required, 0, &n, d);
    if (rc < 0)
        return rc;
    *out = rc > 0 ? def : n->text;
    return 0;
}

int owt_cfg_get_enum(const struct owt_cfg_node *map, const char *key, int required, int def,
                     const char *const *choices, int *out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = get_scalar(map, key, required, 0, &n, d);
    if (rc < 0)
        return rc;
    if (rc > 0) {
        *out = def;
        return 0;
    }
    char list[256] = "";
    for (int i = 0; choices[i]; i++) {
        if (!strcmp(n->text, choices[i])) {
            *out = i;
            return 0;
        }
        size_t l = strlen(list);
        snprintf(list + l, sizeof list - l, "%s%s", i ? ", " : "", choices[i]);
    }
    char q[48];
    return owt_cfg_error(n, d, "'%s': '%s' is not one of: %s", key,
                         owt_cfg_quote(n->text, q, sizeof q), list);
}

int owt_cfg_read_fields(const struct owt_cfg_node *map, const struct owt_cfg_field *fields,
                        size_t n, void *base, struct owt_diag *d)
{
    int rc = 0;
    for (size_t i = 0; rc == 0 && i < n; i++) {
        const struct owt_cfg_field *f = &fields[i];
        void *v = (char *)base + f->offset;
        switch (f->kind) {
        case OWT_CFG_F_DOUBLE: {
            double def = f->keep ? *(double *)v : f->def;
            rc = owt_cfg_get_double(map, f->key, f->required, def, f->lo, f->hi, v, d);
            break;
        }
        case OWT_CFG_F_INT: {
            int64_t def = f->keep ? *(int64_t *)v : (int64_t)f->def;
            rc = owt_cfg_get_int(map, f->key, f->required, def, (int64_t)f->lo, (int64_t)f->hi, v,
                                 d);
            break;
        }
        case OWT_CFG_F_BOOL:
            rc =
                owt_cfg_get_bool(map, f->key, f->required, f->keep ? *(int *)v : (int)f->def, v, d);
            break;
        case OWT_CFG_F_STRING:
            rc = owt_cfg_get_string(map, f->key, f->required,
                                    f->keep ? *(const char **)v : f->def_s, v, d);
            break;
        case OWT_CFG_F_ENUM:
            rc = owt_cfg_get_enum(map, f->key, f->required, f->keep ? *(int *)v : (int)f->def,
                                  f->choices, v, d);
            break;
        default:
            rc = owt_diag_set(d, OWT_E_CONFIG, owt_cfg_file(map), owt_cfg_line(map),
                              "'%s': unknown field kind", f->key);
        }
    }
    return rc;
}

int owt_cfg_get_doubles(const struct owt_cfg_node *map, const char *key, int required, double *out,
                        size_t max, size_t *count, struct owt_diag *d)
{
    *count = 0;
    if (!owt_cfg_key_has_unit(last_key(key)))
        return owt_diag_set(d, OWT_E_UNIT, owt_cfg_file(map), owt_cfg_line(map),
                            "key '%s' has no unit suffix", key);
    const struct owt_cfg_node *n = owt_cfg_child(map, key);
    if (!n)
        return required ? owt_cfg_error(map, d, "missing key '%s'", key) : 0;
    if (n->kind != OWT_CFG_SEQ)
        return owt_cfg_error(n, d, "'%s' must be a list of numbers", key);
    if (n->n > max)
        return owt_cfg_error(n, d, "'%s' has %zu values, at most %zu allowed", key, n->n, max);
    for (size_t i = 0; i < n->n; i++) {
        const struct owt_cfg_node *it = n->kids[i];
        if (it->kind != OWT_CFG_SCALAR)
            return owt_cfg_error(it, d, "'%s'[%zu] must be a number", key, i);
        int rc = parse_double(it, key, &out[i], d);
        if (rc)
            return rc;
        ((struct owt_cfg_node *)it)->used = 1;
    }
    *count = n->n;
    return 0;
}

int owt_cfg_get_path(const struct owt_cfg_node *map, const char *key, int required, char *buf,
                     size_t size, struct owt_diag *d)
{
    const char *rel;
    int rc = owt_cfg_get_string(map, key, required, NULL, &rel, d);
    if (rc)
        return rc;
    if (!rel) {
        if (size)
            buf[0] = '\0';
        return 0;
    }
    const struct owt_cfg_node *n = owt_cfg_child(map, key);
    char dir[1024];
    dir_of(n->file, dir, sizeof dir); /* a --set value: relative to the file that had the key */
    int w = rel[0] == '/' ? snprintf(buf, size, "%s", rel) : snprintf(buf, size, "%s%s", dir, rel);
    if (w < 0 || (size_t)w >= size)
        return owt_cfg_error(n, d, "'%s': path too long", key);
    return 0;
}

int owt_cfg_set(struct owt_cfg *c, const char *assignment, struct owt_diag *d)
{
    if (!c || !assignment)
        return owt_diag_set(d, OWT_E_CONFIG, "--set", 0, "no document or assignment");
    const char *eq = strchr(assignment, '=');
    char q[48];
    if (!eq || eq == assignment)
        return owt_diag_set(d, OWT_E_CONFIG, "--set", 0, "'%s' is not key=value",
                            owt_cfg_quote(assignment, q, sizeof q));
    char key[256];
    size_t kl = (size_t)(eq - assignment);
    if (kl >= sizeof key)
        return owt_diag_set(d, OWT_E_CONFIG, "--set", 0, "key too long");
    memcpy(key, assignment, kl);
    key[kl] = '\0';
    struct owt_cfg_node *n = (struct owt_cfg_node *)owt_cfg_child(c->root, key);
    if (!n)
        return owt_diag_set(d, OWT_E_NOTFOUND, "--set", 0, "no configuration key '%s'",
                            owt_cfg_quote(key, q, sizeof q));
    if (n->kind != OWT_CFG_SCALAR)
        return owt_diag_set(d, OWT_E_CONFIG, "--set", 0, "'%s' is not a single value",
                            owt_cfg_quote(key, q, sizeof q));
    n->used = 0; /* the module that reads it marks it again */
    char *v = dup_str(eq + 1);
    /* errors about the value name the --set argument, not the file it replaced */
    char origin[200];
    snprintf(origin, sizeof origin, "--set %s", assignment);
    char *org = dup_str(origin);
    if (!v || !org) {
        free(v);
        free(org);
        return OWT_E_NOMEM;
    }
    free(n->text);
    n->text = v;
    free(n->origin);
    n->origin = org;
    return 0;
}

static int find_unused(const struct owt_cfg_node *n, struct owt_diag *d)
{
    if (n->kind == OWT_CFG_SCALAR)
        return 0;
    for (size_t i = 0; i < n->n; i++) {
        const struct owt_cfg_node *k = n->kids[i];
        char q[48];
        if (n->kind == OWT_CFG_MAP && !k->used)
            return owt_diag_set(d, OWT_E_CONFIG, n->file, n->key_lines[i], "unknown key '%s'",
                                owt_cfg_quote(n->keys[i], q, sizeof q));
        if (k->used) {
            int rc = find_unused(k, d);
            if (rc)
                return rc;
        }
    }
    return 0;
}

int owt_cfg_check_unused(const struct owt_cfg *c, struct owt_diag *d)
{
    return c && c->root ? find_unused(c->root, d) : 0;
}
