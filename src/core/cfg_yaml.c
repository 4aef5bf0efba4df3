/* cfg_yaml.c: YAML configuration documents parsed into the tree of cfg_impl.h through
 * libyaml's event parser, with `!include` resolution (owt/cfg.h): the allowed roots, the
 * include chain for loops, and errors naming the including file and line. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "cfg_impl.h"
#include "owt/file.h"
#include "owt/paths.h"

/* Configuration files are small; a larger one is refused (EFBIG). */
#define CFG_MAX_FILE_B (64u << 20)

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
    char *s = cfg_dup_str(name);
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
    int rc = owt_file_read(path, CFG_MAX_FILE_B, &text, &len);
    if (rc < 0)
        return owt_diag_set(d, rc, path, 0, "cannot read: %s", owt_strerror(rc));
    const char *file = doc_add_file(doc, path);
    if (!file) {
        free(text);
        return OWT_E_NOMEM;
    }
    doc->chain[include_depth] = file;
    char dir[1024];
    cfg_dir_of(path, dir, sizeof dir);
    rc = parse_text(doc, text, len, file, dir, include_depth, out, d);
    free(text);
    return rc;
}

struct frame_ {
    struct owt_cfg_node *node;
    char *pending_key; /* map: key waiting for its value */
    int pending_line;
};

/* One text being parsed: its file, the directory its includes resolve from, and the stack
 * of collections open. */
struct parse_ {
    struct owt_cfg *doc;
    const char *file, *base_dir;
    int include_depth;
    struct owt_diag *d;
    struct frame_ stack[CFG_MAX_DEPTH];
    int depth;
};

/* The innermost open mapping when it waits for a key, else NULL. */
static struct frame_ *key_frame(struct parse_ *ps)
{
    struct frame_ *fr = ps->depth > 0 ? &ps->stack[ps->depth - 1] : NULL;
    return fr && fr->node->kind == OWT_CFG_MAP && !fr->pending_key ? fr : NULL;
}

/* A mapping key: untagged and not yet in the mapping. */
static int on_key(struct parse_ *ps, struct frame_ *fr, const char *val, const char *tag, int line)
{
    if (tag)
        return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line, "tagged mapping key");
    const struct owt_cfg_node *m = fr->node;
    char q[48];
    for (size_t i = 0; i < m->n; i++)
        if (!strcmp(m->keys[i], val))
            return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line,
                                "duplicate key '%s' (first at line %d)",
                                owt_cfg_quote(val, q, sizeof q), m->key_lines[i]);
    fr->pending_key = cfg_dup_str(val);
    fr->pending_line = line;
    return fr->pending_key ? 0 : OWT_E_NOMEM;
}

/* `!include val`: the included file's root in *made. An error inside the included file keeps
 * its own file and line; one about the file as a whole names the including line. */
static int on_include(struct parse_ *ps, const char *val, int line, struct owt_cfg_node **made)
{
    if (ps->include_depth >= CFG_MAX_INCLUDE_DEPTH)
        return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line, "includes nested too deeply");
    char *real = NULL;
    int rc = resolve_include(ps->doc, ps->base_dir, val, ps->include_depth, &real, ps->file, line,
                             ps->d);
    if (rc)
        return rc;
    char path[2048], q[48];
    snprintf(path, sizeof path, "%s%s", val[0] == '/' ? "" : ps->base_dir, val);
    struct owt_diag sub;
    memset(&sub, 0, sizeof sub);
    rc = load_file(ps->doc, path, real, ps->include_depth + 1, made, &sub);
    if (!rc)
        return 0;
    if (sub.line > 0) {
        if (ps->d)
            *ps->d = sub;
    } else {
        owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line, "!include '%s': %s",
                     owt_cfg_quote(val, q, sizeof q), sub.msg);
    }
    return OWT_E_CONFIG;
}

/* A scalar: a key, an include, or a value (*made). */
static int on_scalar(struct parse_ *ps, const yaml_event_t *ev, int line,
                     struct owt_cfg_node **made)
{
    const char *val = (const char *)ev->data.scalar.value;
    const char *tag = (const char *)ev->data.scalar.tag;
    struct frame_ *fr = key_frame(ps);
    if (fr)
        return on_key(ps, fr, val, tag, line);
    if (tag && !strcmp(tag, "!include"))
        return on_include(ps, val, line, made);
    if (tag && strcmp(tag, "tag:yaml.org,2002:str") != 0) {
        char q[48];
        return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line, "unsupported tag '%s'",
                            owt_cfg_quote(tag, q, sizeof q));
    }
    *made = node_new(OWT_CFG_SCALAR, ps->file, line);
    return *made && ((*made)->text = cfg_dup_str(val)) ? 0 : OWT_E_NOMEM;
}

/* The start of a mapping or sequence: a new open collection. */
static int on_start(struct parse_ *ps, enum owt_cfg_kind kind, int line)
{
    if (key_frame(ps))
        return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line,
                            "complex mapping keys are not supported");
    if (ps->depth == CFG_MAX_DEPTH)
        return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line, "nesting deeper than %d",
                            CFG_MAX_DEPTH);
    struct frame_ *fr = &ps->stack[ps->depth];
    fr->node = node_new(kind, ps->file, line);
    fr->pending_key = NULL;
    fr->pending_line = 0;
    if (!fr->node)
        return OWT_E_NOMEM;
    ps->depth++;
    return 0;
}

/* One event; a finished node in *made. *done at the end of the stream. */
static int on_event(struct parse_ *ps, const yaml_event_t *ev, int *docs, int *done,
                    struct owt_cfg_node **made)
{
    int line = (int)ev->start_mark.line + 1;
    switch (ev->type) {
    case YAML_STREAM_END_EVENT:
        *done = 1;
        return 0;
    case YAML_DOCUMENT_START_EVENT:
        if (++*docs > 1)
            return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line, "more than one YAML document");
        return 0;
    case YAML_ALIAS_EVENT:
        return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line, "YAML aliases are not supported");
    case YAML_SCALAR_EVENT:
        return on_scalar(ps, ev, line, made);
    case YAML_SEQUENCE_START_EVENT:
        return on_start(ps, OWT_CFG_SEQ, line);
    case YAML_MAPPING_START_EVENT:
        return on_start(ps, OWT_CFG_MAP, line);
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT:
        if (ps->depth == 0) /* libyaml balances its events; never read below the stack */
            return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line,
                                "unbalanced end of a collection");
        *made = ps->stack[--ps->depth].node;
        return 0;
    default:
        return 0;
    }
}

/* A finished node into its parent (or as the root); freed on failure. */
static int attach(struct parse_ *ps, struct owt_cfg_node *made, struct owt_cfg_node **root)
{
    if (ps->depth == 0) {
        if (*root) { /* libyaml gives one root per document; never leak a second */
            int line = made->line;
            cfg_node_free(made);
            return owt_diag_set(ps->d, OWT_E_CONFIG, ps->file, line, "more than one root node");
        }
        *root = made;
        return 0;
    }
    struct frame_ *fr = &ps->stack[ps->depth - 1];
    int rc = node_append(fr->node, fr->pending_key, fr->pending_line, made);
    if (rc)
        cfg_node_free(made);
    else
        fr->pending_key = NULL;
    return rc;
}

static int parse_text(struct owt_cfg *doc, const char *text, size_t len, const char *file,
                      const char *base_dir, int include_depth, struct owt_cfg_node **out,
                      struct owt_diag *d)
{
    yaml_parser_t p;
    yaml_event_t ev;
    struct parse_ ps = {.doc = doc,
                        .file = file,
                        .base_dir = base_dir,
                        .include_depth = include_depth,
                        .d = d,
                        .depth = 0};
    int rc = 0, done = 0, docs = 0;
    struct owt_cfg_node *root = NULL;

    *out = NULL;
    if (!yaml_parser_initialize(&p))
        return OWT_E_NOMEM;
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    while (!done && !rc) {
        if (!yaml_parser_parse(&p, &ev)) {
            int line = (int)p.problem_mark.line + 1;
            rc = owt_diag_set(d, OWT_E_CONFIG, file, line, "YAML syntax: %s%s%s",
                              p.problem ? p.problem : "error", p.context ? " " : "",
                              p.context ? p.context : "");
            break;
        }
        struct owt_cfg_node *made = NULL;
        rc = on_event(&ps, &ev, &docs, &done, &made);
        if (!rc && made)
            rc = attach(&ps, made, &root);
        else if (rc && made)
            cfg_node_free(made);
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&p);
    while (ps.depth > 0) {
        ps.depth--;
        free(ps.stack[ps.depth].pending_key);
        cfg_node_free(ps.stack[ps.depth].node); /* not yet attached to its parent */
    }
    if (rc) {
        cfg_node_free(root);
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
    cfg_dir_of(path, dir, sizeof dir);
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
