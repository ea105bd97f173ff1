/* Private to lib/model/: the model record. Everything outside lib/model/ fills a model through
 * its constructor (model/build.h) and reads it through trike/model.h. */
#ifndef TRIKE_MODEL_MODEL_IMPL_H
#define TRIKE_MODEL_MODEL_IMPL_H

#include "model/build.h"

struct trike_model {
    trike_kind kind;
    char name[128];
    char source[256];
    unsigned long long hash; /* trike_model_hash */
    double speed;
    int has_speed;
    int n, m, p, nq, nw;
    int nmat;
    const char *matname[TRIKE_MODEL_MAXMAT];
    trike_spmat mat[TRIKE_MODEL_MAXMAT];
    int present[TRIKE_MODEL_MAXMAT];  /* given in the file */
    int identity[TRIKE_MODEL_MAXMAT]; /* defaulted to the identity (else zero) */
    int line[TRIKE_MODEL_MAXMAT], col[TRIKE_MODEL_MAXMAT];
    trike_names states, inputs, outputs, coords;
    trike_names labels; /* mode label per coordinate (generic models: the coordinate names) */
    int nparams;                /* vehicle kinds: the physical parameters, for info */
    const char *param_name[TRIKE_MODEL_MAX_PARAMS]; /* static strings: "sprung_mass [kg]" */
    double params[TRIKE_MODEL_MAX_PARAMS];
    /* what the kind's builder keeps (vehicle kinds: the typed parameters), and the kind's
       mode naming; NULL ops: the generic naming by dominant coordinate */
    const trike_model_ops *ops;
    void *kind_data;
    const trike_model_param_ops *param_ops; /* NULL: the matrix entries (model/param.c) */
    /* the parameter a builder's error or warning is about ("wheels.front.x"; "" the whole
       model), so that a file reader can point at its place */
    char err_key[96];
    int nwarn;
    char warn_key[TRIKE_MODEL_MAX_WARNINGS][96];
    trike_diag warn[TRIKE_MODEL_MAX_WARNINGS];
};

#endif
