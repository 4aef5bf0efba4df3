/* cfg_impl.h: the document tree shared by the configuration reader's parts (cfg.c tree
 * access, cfg_yaml.c the YAML parser and includes, cfg_get.c the typed getters and field
 * tables). Private to src/core. */
#ifndef OWT_CFG_IMPL_H
#define OWT_CFG_IMPL_H

#include "owt/cfg.h"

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

char *cfg_dup_str(const char *s);
void cfg_node_free(struct owt_cfg_node *n);
/* Directory part of path ("" for a bare name, else ending in '/'), into buf. */
void cfg_dir_of(const char *path, char *buf, size_t size);

#endif
