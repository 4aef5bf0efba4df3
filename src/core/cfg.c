/* cfg.c: the configuration document tree (owt/cfg.h): lookups that mark keys used, errors
 * naming file and line, --set overrides and the unused-key check. The YAML parser and the
 * includes are in cfg_yaml.c, the typed getters and field tables in cfg_get.c.
 *
 * libyaml is a well-kept Debian package (libyaml-0-2) and gives exact marks for every
 * event; the schema layer (typed getters, unit-suffix rule, unused-key check) is ours
 * because libcyaml's schema errors do not carry the line of the offending key. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfg_impl.h"

char *cfg_dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

void cfg_node_free(struct owt_cfg_node *n)
{
    if (!n)
        return;
    for (size_t i = 0; i < n->n; i++) {
        cfg_node_free(n->kids[i]);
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
    cfg_node_free((*c)->root);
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

void cfg_dir_of(const char *path, char *buf, size_t size)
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
    char *v = cfg_dup_str(eq + 1);
    /* errors about the value name the --set argument, not the file it replaced */
    char origin[200];
    snprintf(origin, sizeof origin, "--set %s", assignment);
    char *org = cfg_dup_str(origin);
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
