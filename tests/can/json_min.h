/* json_min.h: a minimal JSON reader for the test vectors in tests/data/can (tests only).
 *
 * The whole document is parsed into a flat node array; numbers keep their token text so
 * 64-bit integers above 2^53 are read exactly with strtoull. Recursion depth is that of the
 * (trusted, shallow) vector files. Strings keep \" and \\ unescaped; other escapes verbatim. */
#ifndef OWT_TEST_JSON_MIN_H
#define OWT_TEST_JSON_MIN_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum jkind { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ };

struct jnode {
    enum jkind kind;
    char *text; /* J_STR value, J_NUM token, object key for members */
    char *key;  /* key when the node is an object member */
    int b;      /* J_BOOL */
    int first;  /* first child index, -1 */
    int next;   /* next sibling index, -1 */
    int n;      /* children */
};

struct jdoc {
    struct jnode *v;
    int n, cap;
    const char *s;
    size_t pos, len;
};

static inline int jnew_(struct jdoc *d)
{
    if (d->n == d->cap) {
        d->cap = d->cap ? 2 * d->cap : 1024;
        d->v = (struct jnode *)realloc(d->v, (size_t)d->cap * sizeof *d->v);
        if (!d->v)
            abort();
    }
    memset(&d->v[d->n], 0, sizeof d->v[0]);
    d->v[d->n].first = d->v[d->n].next = -1;
    return d->n++;
}

static inline void jws_(struct jdoc *d)
{
    while (d->pos < d->len && strchr(" \t\r\n", d->s[d->pos]))
        d->pos++;
}

static inline char *jstr_(struct jdoc *d)
{
    size_t cap = 16, o = 0;
    char *out = (char *)malloc(cap);
    if (!out)
        abort();
    d->pos++; /* opening quote */
    while (d->pos < d->len && d->s[d->pos] != '"') {
        char c = d->s[d->pos++];
        if (c == '\\' && d->pos < d->len) {
            char e = d->s[d->pos++];
            c = e == 'n' ? '\n' : e == 't' ? '\t' : e;
        }
        if (o + 2 > cap) {
            char *p = (char *)realloc(out, cap *= 2);
            if (!p)
                abort(); /* tests only: out of memory ends the test, as jnew_ does */
            out = p;
        }
        out[o++] = c;
    }
    d->pos++;
    out[o] = 0;
    return out;
}

static inline int jval_(struct jdoc *d)
{
    jws_(d);
    int i = jnew_(d);
    char c = d->s[d->pos];
    if (c == '{' || c == '[') {
        d->v[i].kind = c == '{' ? J_OBJ : J_ARR;
        d->pos++;
        int last = -1;
        for (;;) {
            jws_(d);
            if (d->s[d->pos] == (c == '{' ? '}' : ']')) {
                d->pos++;
                break;
            }
            char *key = NULL;
            if (c == '{') {
                key = jstr_(d);
                jws_(d);
                d->pos++; /* : */
            }
            int ch = jval_(d);
            d->v[ch].key = key;
            if (last < 0)
                d->v[i].first = ch;
            else
                d->v[last].next = ch;
            last = ch;
            d->v[i].n++;
            jws_(d);
            if (d->s[d->pos] == ',')
                d->pos++;
        }
    } else if (c == '"') {
        d->v[i].kind = J_STR;
        char *t = jstr_(d);
        d->v[i].text = t;
    } else if (!strncmp(d->s + d->pos, "true", 4) || !strncmp(d->s + d->pos, "false", 5)) {
        d->v[i].kind = J_BOOL;
        d->v[i].b = c == 't';
        d->pos += c == 't' ? 4 : 5;
    } else if (!strncmp(d->s + d->pos, "null", 4)) {
        d->v[i].kind = J_NULL;
        d->pos += 4;
    } else {
        size_t st = d->pos;
        while (d->pos < d->len && strchr("+-0123456789.eE", d->s[d->pos]))
            d->pos++;
        d->v[i].kind = J_NUM;
        d->v[i].text = (char *)malloc(d->pos - st + 1);
        memcpy(d->v[i].text, d->s + st, d->pos - st);
        d->v[i].text[d->pos - st] = 0;
    }
    return i;
}

/* Load path; returns 0 or -1. Root is node 0. */
static inline int jload(struct jdoc *d, const char *path)
{
    FILE *f = fopen(path, "rb");
    memset(d, 0, sizeof *d);
    if (!f)
        return -1;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = (char *)malloc((size_t)n + 1);
    if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
        fclose(f);
        free(buf);
        return -1;
    }
    fclose(f);
    buf[n] = 0;
    d->s = buf;
    d->len = (size_t)n;
    jval_(d);
    return 0;
}

static inline void jfree(struct jdoc *d)
{
    for (int i = 0; i < d->n; i++) {
        free(d->v[i].text);
        free(d->v[i].key);
    }
    free(d->v);
    free((void *)d->s);
    memset(d, 0, sizeof *d);
}

/* Member of object node i named key, or -1. */
static inline int jget(const struct jdoc *d, int i, const char *key)
{
    if (i < 0 || i >= d->n || d->v[i].kind != J_OBJ) /* a failed jload has no node 0 */
        return -1;
    for (int c = d->v[i].first; c >= 0; c = d->v[c].next)
        if (d->v[c].key && !strcmp(d->v[c].key, key))
            return c;
    return -1;
}

static inline const char *jstr(const struct jdoc *d, int i, const char *key)
{
    int c = jget(d, i, key);
    return c >= 0 && (d->v[c].kind == J_STR || d->v[c].kind == J_NUM) ? d->v[c].text : NULL;
}

static inline int jbool(const struct jdoc *d, int i, const char *key, int def)
{
    int c = jget(d, i, key);
    return c >= 0 && d->v[c].kind == J_BOOL ? d->v[c].b : def;
}

#endif
