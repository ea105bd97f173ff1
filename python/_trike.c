/* trike._trike: the C extension under the `trike` Python package (python/trike/__init__.py,
 * docs/python.md). It calls libtrike's C API directly, not the CLI: a Model owns a built
 * trike_model; every call that computes allocates its workspace, releases the GIL while it
 * runs, and returns new numpy arrays (copies: nothing points into the model). Errors become
 * trike.ModelError (with file, line, column and message) for a model or a numerical failure,
 * ValueError for a bad argument; nothing is printed. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <pythread.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>
#include <complex.h>
#include <dlfcn.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "trike/trike.h"

static PyObject *ModelError;

/* a str from the library's UTF-8 text: its messages and labels are cut at a fixed number of
   bytes, which can split a character (a mode label of 31 accented letters and " 2" gave
   SystemError); such bytes become U+FFFD, never an exception */
static PyObject *text(const char *s)
{
    return PyUnicode_DecodeUTF8(s ? s : "", (Py_ssize_t)strlen(s ? s : ""), "replace");
}

/* obj.name = value, value's reference dropped (SetAttr takes none) */
static void set_attr(PyObject *obj, const char *name, PyObject *value)
{
    if (value)
        PyObject_SetAttrString(obj, name, value);
    Py_XDECREF(value);
}

/* ---- errors ----------------------------------------------------------------------------- */

/* trike.ModelError(message) with .file, .line, .column, .message and .status from a diagnostic */
static PyObject *raise_diag(int status, const trike_diag *d)
{
    if (PyErr_Occurred()) /* a MemoryError from numpy, say: it is the error */
        return NULL;
    if (status == TRIKE_ENOMEM)
        return PyErr_NoMemory();
    char buf[2048];
    if (d && d->message[0])
        trike_diag_format(d, buf, sizeof buf);
    else
        snprintf(buf, sizeof buf, "%s", trike_strerror(status));
    PyObject *msg = text(buf), *e = msg ? PyObject_CallOneArg(ModelError, msg) : NULL;
    Py_XDECREF(msg);
    if (!e)
        return NULL;
    const int has = d && d->message[0];
    set_attr(e, "file", text(has ? d->file : ""));
    set_attr(e, "line", PyLong_FromLong(has ? d->line : 0));
    set_attr(e, "column", PyLong_FromLong(has ? d->column : 0));
    set_attr(e, "message", text(has ? d->message : trike_strerror(status)));
    set_attr(e, "status", PyLong_FromLong(status));
    PyErr_SetObject(ModelError, e);
    Py_DECREF(e);
    return NULL;
}

/* ---- the Model type ------------------------------------------------------------------- */

typedef struct {
    PyObject_HEAD trike_model *model;
    /* the modes workspace, made on the first modes() call and kept: making it (evaluator,
       modal storage, label tracker) took 470 us of a 550 us call. One thread at a time uses
       it (the lock); a call that finds it taken makes its own. */
    trike_model_modes *mm;
    PyThread_type_lock lock;
} ModelObject;

static void model_dealloc(ModelObject *self)
{
    trike_model_modes_free(self->mm);
    if (self->lock)
        PyThread_free_lock(self->lock);
    trike_model_free(self->model);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static PyTypeObject ModelType;

static PyObject *wrap(trike_model *m)
{
    ModelObject *o = PyObject_New(ModelObject, &ModelType);
    if (!o) {
        trike_model_free(m);
        return NULL;
    }
    o->model = m;
    o->mm = NULL;
    o->lock = PyThread_allocate_lock();
    if (!o->lock) {
        Py_DECREF(o);
        return PyErr_NoMemory();
    }
    return (PyObject *)o;
}

/* overrides from a list of (key, value) string pairs; keys and values point into the list's
   strings, which live as long as the list */
static int overrides(PyObject *list, trike_override **ov, size_t *nov)
{
    *ov = NULL;
    *nov = 0;
    if (!list || list == Py_None)
        return 0;
    if (!PyList_Check(list)) {
        PyErr_SetString(PyExc_TypeError, "overrides: a list of (key, value) strings");
        return -1;
    }
    const Py_ssize_t n = PyList_Size(list);
    *ov = PyMem_Calloc((size_t)(n ? n : 1), sizeof **ov);
    if (!*ov) {
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *it = PyList_GetItem(list, i);
        const char *k, *v;
        if (!PyTuple_Check(it) || !PyArg_ParseTuple(it, "ss", &k, &v)) {
            PyMem_Free(*ov);
            *ov = NULL;
            if (!PyErr_Occurred())
                PyErr_SetString(PyExc_TypeError, "overrides: a list of (key, value) strings");
            return -1; /* ParseTuple's own error: a NUL character, not a str */
        }
        (*ov)[i] = (trike_override){k, v};
    }
    *nov = (size_t)n;
    return 0;
}

static PyObject *py_load_file(PyObject *self, PyObject *args)
{
    (void)self;
    const char *path;
    PyObject *list = NULL;
    if (!PyArg_ParseTuple(args, "s|O", &path, &list))
        return NULL;
    trike_override *ov;
    size_t nov;
    if (overrides(list, &ov, &nov) < 0)
        return NULL;
    trike_model *m = NULL;
    trike_diag d = {0};
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = trike_model_read_file(path, ov, nov, &m, &d);
    Py_END_ALLOW_THREADS PyMem_Free(ov);
    return rc == TRIKE_OK ? wrap(m) : raise_diag(rc, &d);
}

static PyObject *py_load_text(PyObject *self, PyObject *args)
{
    (void)self;
    const char *text, *name;
    Py_ssize_t len;
    PyObject *list = NULL;
    if (!PyArg_ParseTuple(args, "s#s|O", &text, &len, &name, &list))
        return NULL;
    trike_override *ov;
    size_t nov;
    if (overrides(list, &ov, &nov) < 0)
        return NULL;
    trike_model *m = NULL;
    trike_diag d = {0};
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = trike_model_read_string(text, (size_t)len, name, ov, nov, &m, &d);
    Py_END_ALLOW_THREADS PyMem_Free(ov);
    return rc == TRIKE_OK ? wrap(m) : raise_diag(rc, &d);
}

static PyObject *py_default_vehicle(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *list = NULL;
    if (!PyArg_ParseTuple(args, "|O", &list))
        return NULL;
    trike_override *ov;
    size_t nov;
    if (overrides(list, &ov, &nov) < 0)
        return NULL;
    trike_model *m = NULL;
    trike_diag d = {0};
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = trike_model_read_default(ov, nov, &m, &d);
    Py_END_ALLOW_THREADS PyMem_Free(ov);
    return rc == TRIKE_OK ? wrap(m) : raise_diag(rc, &d);
}

static PyObject *py_default_text(PyObject *self, PyObject *args)
{
    (void)self;
    (void)args;
    return text(trike_model_default_text());
}

/* ---- conversions -------------------------------------------------------------------------- */

static PyObject *names_list(const trike_names *n)
{
    PyObject *l = PyList_New(n ? n->count : 0);
    for (int i = 0; l && n && i < n->count; i++)
        PyList_SET_ITEM(l, i, text(n->name[i]));
    return l;
}

static PyObject *mat_array(const trike_mat *m)
{
    npy_intp dims[2] = {m->rows, m->cols};
    PyObject *a = PyArray_ZEROS(2, dims, NPY_DOUBLE, 0);
    if (!a)
        return NULL;
    double *p = PyArray_DATA((PyArrayObject *)a);
    for (int i = 0; i < m->rows; i++)
        for (int j = 0; j < m->cols; j++)
            p[(size_t)i * m->cols + j] = TRIKE_MAT_AT(*m, i, j);
    return a;
}

static PyObject *complex_array(const double complex *z, npy_intp n)
{
    PyObject *a = PyArray_SimpleNew(1, &n, NPY_CDOUBLE);
    if (a && n)
        memcpy(PyArray_DATA((PyArrayObject *)a), z, (size_t)n * sizeof *z);
    return a;
}

static PyObject *double_array(const double *x, npy_intp n)
{
    PyObject *a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
    if (a && n)
        memcpy(PyArray_DATA((PyArrayObject *)a), x, (size_t)n * sizeof *x);
    return a;
}

/* a new dict from key/value pairs; steals the values (NULL values: the dict is dropped) */
static PyObject *dict_of(int n, const char *const *keys, PyObject **vals)
{
    PyObject *d = PyDict_New();
    int ok = d != NULL;
    for (int i = 0; i < n; i++) {
        ok = ok && vals[i] && PyDict_SetItemString(d, keys[i], vals[i]) == 0;
        Py_XDECREF(vals[i]);
    }
    if (!ok) {
        Py_XDECREF(d);
        return NULL;
    }
    return d;
}

/* a 1-D float64 array from any sequence of numbers (a new reference) */
static PyArrayObject *as_doubles(PyObject *o)
{
    return (PyArrayObject *)PyArray_FROMANY(o, NPY_DOUBLE, 0, 1, NPY_ARRAY_IN_ARRAY);
}

/* ---- methods ---------------------------------------------------------------------------- */

static PyObject *m_info(ModelObject *self, PyObject *args)
{
    (void)args;
    double u = NAN;
    const int has = trike_model_speed(self->model, &u);
    PyObject *params = PyDict_New();
    const char *pname;
    double pval;
    for (int i = 0; params && trike_model_param(self->model, i, &pname, &pval); i++) {
        PyObject *x = PyFloat_FromDouble(pval);
        if (!x || PyDict_SetItemString(params, pname, x) != 0)
            Py_CLEAR(params);
        Py_XDECREF(x);
    }
    static const char *const keys[] = {"name", "states", "inputs", "outputs", "coords", "speed", "source", "params"};
    PyObject *v[8] = {text(trike_model_name(self->model)), names_list(trike_model_states(self->model)),
                      names_list(trike_model_inputs(self->model)), names_list(trike_model_outputs(self->model)),
                      names_list(trike_model_coords(self->model)), has ? PyFloat_FromDouble(u) : Py_NewRef(Py_None),
                      text(trike_model_source(self->model)), params};
    return dict_of(8, keys, v);
}

/* the system at u: (A, B, C, D, E or None) */
static PyObject *m_ss(ModelObject *self, PyObject *args)
{
    double u;
    if (!PyArg_ParseTuple(args, "d", &u))
        return NULL;
    trike_eval *ev = NULL;
    const trike_ss *sys = NULL;
    trike_diag d = {0};
    int rc = trike_eval_alloc(self->model, &ev);
    if (rc == TRIKE_OK) {
        Py_BEGIN_ALLOW_THREADS rc = trike_eval_at(ev, u, &sys, &d);
        Py_END_ALLOW_THREADS
    }
    if (rc != TRIKE_OK) {
        trike_eval_free(ev);
        return raise_diag(rc, &d);
    }
    PyObject *r = Py_BuildValue("(NNNNN)", mat_array(&sys->A), mat_array(&sys->B), mat_array(&sys->C),
                                mat_array(&sys->D), sys->E.data ? mat_array(&sys->E) : Py_NewRef(Py_None));
    trike_eval_free(ev);
    return r;
}

/* the modes at each speed of a 1-D array: per speed a dict of arrays */
static PyObject *m_modes(ModelObject *self, PyObject *args)
{
    PyObject *uo;
    if (!PyArg_ParseTuple(args, "O", &uo))
        return NULL;
    PyArrayObject *ua = as_doubles(uo);
    if (!ua)
        return NULL;
    const npy_intp nu = PyArray_SIZE(ua);
    const double *us = PyArray_DATA(ua);
    trike_model_modes *mm = NULL;
    const int mine = PyThread_acquire_lock(self->lock, NOWAIT_LOCK); /* the model's workspace */
    int rc = TRIKE_OK;
    if (mine && !self->mm)
        rc = trike_model_modes_alloc(self->model, &self->mm);
    if (mine)
        mm = self->mm;
    else
        rc = trike_model_modes_alloc(self->model, &mm);
    PyObject *out = rc == TRIKE_OK ? PyList_New(nu) : NULL;
    trike_diag d = {0};
    for (npy_intp k = 0; out && rc == TRIKE_OK && k < nu; k++) {
        trike_modes_report rep;
        Py_BEGIN_ALLOW_THREADS rc = trike_model_modes_at(mm, us[k], &rep, &d);
        Py_END_ALLOW_THREADS if (rc != TRIKE_OK) break;
        const trike_modes *md = rep.modes;
        const npy_intp nm = md->count;
        PyObject *eig = PyArray_SimpleNew(1, &nm, NPY_CDOUBLE), *wn = PyArray_SimpleNew(1, &nm, NPY_DOUBLE);
        PyObject *zeta = PyArray_SimpleNew(1, &nm, NPY_DOUBLE), *cond = PyArray_SimpleNew(1, &nm, NPY_DOUBLE);
        PyObject *stab = PyList_New(nm), *labels = PyList_New(nm), *shapes = NULL;
        const npy_intp sd[2] = {nm, md->ncoord};
        shapes = PyArray_ZEROS(2, (npy_intp *)sd, NPY_CDOUBLE, 0);
        if (!eig || !wn || !zeta || !cond || !stab || !labels || !shapes) {
            Py_XDECREF(eig), Py_XDECREF(wn), Py_XDECREF(zeta), Py_XDECREF(cond), Py_XDECREF(stab);
            Py_XDECREF(labels), Py_XDECREF(shapes);
            Py_CLEAR(out);
            break;
        }
        double complex *pe = PyArray_DATA((PyArrayObject *)eig), *ps = PyArray_DATA((PyArrayObject *)shapes);
        double *pw = PyArray_DATA((PyArrayObject *)wn), *pz = PyArray_DATA((PyArrayObject *)zeta);
        double *pc = PyArray_DATA((PyArrayObject *)cond);
        for (npy_intp i = 0; i < nm; i++) {
            const trike_mode *mo = &md->mode[i];
            pe[i] = mo->eigenvalue;
            pw[i] = mo->wn_hz;
            pz[i] = mo->zeta;
            pc[i] = mo->cond;
            PyList_SET_ITEM(stab, i, text(trike_stability_name(mo->stability)));
            PyList_SET_ITEM(labels, i, text(rep.mode_labels ? rep.mode_labels[i] : ""));
            for (int c = 0; mo->shape && c < md->ncoord; c++)
                ps[i * md->ncoord + c] = mo->shape[c];
        }
        static const char *const keys[] = {"speed", "eigenvalues", "wn_hz", "zeta", "cond", "stability", "labels",
                                           "shapes"};
        PyObject *v[8] = {PyFloat_FromDouble(us[k]), eig, wn, zeta, cond, stab, labels, shapes};
        PyObject *one = dict_of(8, keys, v);
        if (!one) {
            Py_CLEAR(out);
            break;
        }
        PyList_SET_ITEM(out, k, one);
    }
    if (mine)
        PyThread_release_lock(self->lock);
    else
        trike_model_modes_free(mm);
    Py_DECREF(ua);
    if (rc != TRIKE_OK) {
        Py_XDECREF(out);
        return rc == TRIKE_ENOMEM ? PyErr_NoMemory() : raise_diag(rc, &d);
    }
    return out;
}

/* the tracked sweep: speeds, branches (npts x n), labels, critical speeds */
static PyObject *m_sweep(ModelObject *self, PyObject *args)
{
    PyObject *uo;
    int threads = 1;
    if (!PyArg_ParseTuple(args, "Oi", &uo, &threads))
        return NULL;
    if (threads < 1 || threads > 64) {
        PyErr_SetString(PyExc_ValueError, "threads: 1..64");
        return NULL;
    }
    PyArrayObject *ua = as_doubles(uo);
    if (!ua)
        return NULL;
    const int ns = (int)PyArray_SIZE(ua);
    trike_sweep sw = {0};
    trike_sweep_opts so = {threads, 10, 1e-12, 0, NULL, NULL};
    trike_diag d = {0};
    int rc;
    const double *us = PyArray_DATA(ua);
    Py_BEGIN_ALLOW_THREADS rc = trike_sweep_run(self->model, us, ns, &so, &sw, &d);
    Py_END_ALLOW_THREADS Py_DECREF(ua);
    if (rc != TRIKE_OK)
        return rc == TRIKE_EINVAL && !d.message[0] ? (PyErr_SetString(PyExc_ValueError, "speeds must increase"), NULL)
                                                   : raise_diag(rc, &d);
    const npy_intp dims[2] = {sw.npts, sw.n};
    PyObject *eig = PyArray_SimpleNew(2, (npy_intp *)dims, NPY_CDOUBLE);
    if (eig)
        memcpy(PyArray_DATA((PyArrayObject *)eig), sw.eig, (size_t)sw.npts * sw.n * sizeof *sw.eig);
    PyObject *labels = PyList_New(sw.n), *crit = PyList_New(sw.ncrit);
    for (int b = 0; labels && b < sw.n; b++)
        PyList_SET_ITEM(labels, b, text(sw.label[b]));
    for (int c = 0; crit && c < sw.ncrit; c++) {
        const trike_critical *cr = &sw.crit[c];
        static const char *const keys[] = {"branch", "label", "kind", "speed", "eigenvalue"};
        PyObject *v[5] = {PyLong_FromLong(cr->branch), text(cr->label),
                          text(trike_critical_kind_name(cr->kind)), PyFloat_FromDouble(cr->speed),
                          PyComplex_FromDoubles(creal(cr->eigenvalue), cimag(cr->eigenvalue))};
        PyObject *one = dict_of(5, keys, v);
        if (!one) {
            Py_CLEAR(crit);
            break;
        }
        PyList_SET_ITEM(crit, c, one);
    }
    static const char *const keys[] = {"speeds", "eigenvalues", "labels", "critical_speeds"};
    PyObject *v[4] = {double_array(sw.speeds, sw.npts), eig, labels, crit};
    trike_sweep_free(&sw);
    return dict_of(4, keys, v);
}

/* the channel's tf, its SISO system and a frequency workspace on it, at u */
typedef struct {
    trike_eval *ev;
    trike_tf_ws *tw;
    trike_tf tf;
    trike_ss siso;
    trike_freq_ws *fw;
    const trike_ss *sys;
} channel_at;

static void channel_free(channel_at *c)
{
    trike_freq_ws_free(c->fw);
    trike_ss_free(&c->siso);
    trike_tf_free(&c->tf);
    trike_tf_ws_free(c->tw);
    trike_eval_free(c->ev);
}

static int channel_open(const trike_model *model, double u, int in, int out, channel_at *c, trike_diag *d)
{
    memset(c, 0, sizeof *c);
    int rc = trike_eval_alloc(model, &c->ev);
    if (rc == TRIKE_OK) rc = trike_eval_at(c->ev, u, &c->sys, d);
    if (rc == TRIKE_OK && (in < 0 || in >= c->sys->m || out < 0 || out >= c->sys->p))
        rc = TRIKE_EINVAL;
    if (rc == TRIKE_OK) rc = trike_tf_ws_alloc(&c->tw, c->sys->n, c->sys->m, c->sys->p);
    if (rc == TRIKE_OK) rc = trike_tf_alloc(&c->tf, c->sys->n);
    if (rc == TRIKE_OK) rc = trike_tf_compute(c->sys, in, out, &c->tf, c->tw);
    if (rc == TRIKE_OK) rc = trike_ss_alloc(&c->siso, c->sys->n, 1, 1, 0);
    if (rc == TRIKE_OK) rc = trike_ss_channel(c->sys, in, out, &c->siso);
    if (rc == TRIKE_OK) rc = trike_freq_ws_alloc(&c->fw, c->sys->n, 1, 1);
    if (rc == TRIKE_OK) rc = trike_freq_setup(&c->siso, c->fw);
    return rc;
}

static PyObject *channel_error(int rc, const trike_diag *d)
{
    if (rc == TRIKE_EINVAL && !d->message[0]) {
        PyErr_SetString(PyExc_ValueError, "no such input or output (0-based indices)");
        return NULL;
    }
    return raise_diag(rc, d);
}

/* H(j w) on w (rad/s) as trike bode computes it: h, |h|, dB and the continuous phase */
static PyObject *m_freqresp(ModelObject *self, PyObject *args)
{
    int in, out;
    double u, rtol = TRIKE_FREQ_DEFAULT_RTOL;
    PyObject *wo;
    if (!PyArg_ParseTuple(args, "iiOd|d", &in, &out, &wo, &u, &rtol))
        return NULL;
    PyArrayObject *wa = as_doubles(wo);
    if (!wa)
        return NULL;
    const int nw = (int)PyArray_SIZE(wa);
    if (nw < 1) {
        Py_DECREF(wa);
        PyErr_SetString(PyExc_ValueError, "w: at least one frequency");
        return NULL;
    }
    channel_at c;
    trike_diag d = {0};
    trike_bode b = {0};
    int rc, singular = 0;
    const double *w = PyArray_DATA(wa);
    Py_BEGIN_ALLOW_THREADS rc = channel_open(self->model, u, in, out, &c, &d);
    if (rc == TRIKE_OK) trike_freq_set_tolerance(c.fw, rtol);
    if (rc == TRIKE_OK) rc = trike_bode_alloc(&b, nw, 1, 1);
    if (rc == TRIKE_OK && (rc = trike_bode_compute(&c.tf, c.fw, w, nw, &b)) == TRIKE_ESINGULAR) {
        singular = 1; /* |H| = inf at a point, as trike bode writes it */
        rc = TRIKE_OK;
    }
    Py_END_ALLOW_THREADS PyObject *r = NULL;
    if (rc == TRIKE_OK) {
        static const char *const keys[] = {"w", "h", "mag", "mag_db", "phase_deg", "hits_pole"};
        PyObject *v[6] = {double_array(b.w, nw), complex_array(b.h, nw), double_array(b.mag, nw),
                          double_array(b.mag_db, nw), double_array(b.phase_deg, nw), PyBool_FromLong(singular)};
        r = dict_of(6, keys, v);
    } else {
        channel_error(rc, &d);
    }
    trike_bode_free(&b);
    channel_free(&c);
    Py_DECREF(wa);
    return r;
}

/* the transfer function: poles, zeros, gain, DC gain, relative degree, hidden modes */
static PyObject *m_tf(ModelObject *self, PyObject *args)
{
    int in, out;
    double u;
    if (!PyArg_ParseTuple(args, "iid", &in, &out, &u))
        return NULL;
    channel_at c;
    trike_diag d = {0};
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = channel_open(self->model, u, in, out, &c, &d);
    Py_END_ALLOW_THREADS if (rc != TRIKE_OK)
    {
        channel_free(&c);
        return channel_error(rc, &d);
    }
    const trike_tf *t = &c.tf;
    static const char *const keys[] = {"poles", "zeros", "gain", "dcgain", "relative_degree", "minimum_phase",
                                       "hidden_modes", "num", "den"};
    PyObject *v[9] = {complex_array(t->poles, t->npoles), complex_array(t->zeros, t->nzeros), PyFloat_FromDouble(t->gain),
                      PyFloat_FromDouble(t->dcgain), PyLong_FromLong(t->reldeg), PyBool_FromLong(t->minimum_phase),
                      complex_array(t->removed, t->nremoved), double_array(t->num, t->nzeros + 1),
                      double_array(t->den, t->npoles + 1)};
    PyObject *r = dict_of(9, keys, v);
    channel_free(&c);
    return r;
}

/* the stability margins of the channel taken as a loop L in negative feedback */
static PyObject *m_margins(ModelObject *self, PyObject *args)
{
    int in, out;
    double u;
    if (!PyArg_ParseTuple(args, "iid", &in, &out, &u))
        return NULL;
    trike_eval *ev = NULL;
    const trike_ss *sys = NULL;
    trike_margins_ws *ws = NULL;
    trike_margins mg = {0};
    trike_diag d = {0};
    int rc = trike_eval_alloc(self->model, &ev);
    Py_BEGIN_ALLOW_THREADS if (rc == TRIKE_OK) rc = trike_eval_at(ev, u, &sys, &d);
    if (rc == TRIKE_OK && (in < 0 || in >= sys->m || out < 0 || out >= sys->p))
        rc = TRIKE_EINVAL;
    if (rc == TRIKE_OK) rc = trike_margins_ws_alloc(&ws, sys->n, sys->m, sys->p);
    if (rc == TRIKE_OK) rc = trike_margins_alloc(&mg, sys->n);
    if (rc == TRIKE_OK) rc = trike_margins_compute(sys, in, out, &mg, ws);
    Py_END_ALLOW_THREADS PyObject *r = NULL;
    if (rc == TRIKE_OK) {
        PyObject *cr = PyList_New(mg.ncross);
        for (int i = 0; cr && i < mg.ncross; i++) {
            const trike_crossing *x = &mg.cross[i];
            static const char *const ck[] = {"kind", "w", "mag", "phase_deg", "margin", "delay"};
            PyObject *cv[6] = {text(x->kind == TRIKE_CROSS_GAIN ? "gain" : "phase"),
                               PyFloat_FromDouble(x->w), PyFloat_FromDouble(x->mag), PyFloat_FromDouble(x->phase_deg),
                               PyFloat_FromDouble(x->margin), PyFloat_FromDouble(x->delay)};
            PyList_SET_ITEM(cr, i, dict_of(6, ck, cv));
        }
        static const char *const keys[] = {"gm", "gm_db", "w_pc", "pm_deg", "w_gc", "delay_margin", "stable",
                                           "crossings"};
        PyObject *v[8] = {mg.has_gm ? PyFloat_FromDouble(mg.gm) : Py_NewRef(Py_None),
                          mg.has_gm ? PyFloat_FromDouble(mg.gm_db) : Py_NewRef(Py_None),
                          mg.has_gm ? PyFloat_FromDouble(mg.w_pc) : Py_NewRef(Py_None),
                          mg.has_pm ? PyFloat_FromDouble(mg.pm_deg) : Py_NewRef(Py_None),
                          mg.has_pm ? PyFloat_FromDouble(mg.w_gc) : Py_NewRef(Py_None),
                          mg.has_pm ? PyFloat_FromDouble(mg.delay_margin) : Py_NewRef(Py_None),
                          PyBool_FromLong(mg.stable), cr};
        r = dict_of(8, keys, v);
    } else {
        channel_error(rc, &d);
    }
    trike_margins_free(&mg);
    trike_margins_ws_free(ws);
    trike_eval_free(ev);
    return r;
}

/* The time grid of step and sim, as trike sim --t: t_end = nt = 0 the automatic grid;
   t_end > 0 with nt = 0 that long at the automatic grid's step; t_end > 0 and nt >= 2 as
   given. 0, or -1 with a ValueError set. */
static int time_grid(const trike_ss *sys, double *t_end, int *nt)
{
    if (*t_end == 0.0 && *nt == 0)
        return trike_sim_auto_grid(sys, t_end, nt) == TRIKE_OK ? 0 : (PyErr_SetString(PyExc_ValueError, "no automatic time grid for this system: give t_end and nt"), -1);
    if (!(*t_end > 0.0) || !isfinite(*t_end) || *nt < 0 || *nt == 1 || *nt > 100000000) {
        PyErr_SetString(PyExc_ValueError, "t_end > 0 (s) and nt = 0 (the automatic step) or 2 <= nt <= 1e8");
        return -1;
    }
    if (*nt == 0) {
        double ta;
        int na;
        if (trike_sim_auto_grid(sys, &ta, &na) != TRIKE_OK) {
            PyErr_SetString(PyExc_ValueError, "no automatic time step for this system: give nt");
            return -1;
        }
        const double n = ceil(*t_end / (ta / (na - 1))) + 1.0;
        if (!(n <= 100000000.0)) {
            PyErr_SetString(PyExc_ValueError, "t_end at the automatic step needs more than 1e8 samples: give nt");
            return -1;
        }
        *nt = n < 2.0 ? 2 : (int)n;
    }
    return 0;
}

/* the unit step response of every output to input `in` on nt samples from 0 to t_end (both
   0: the automatic grid), with each output's step figures against its channel's DC gain */
static PyObject *m_step(ModelObject *self, PyObject *args)
{
    int in, nt;
    double u, t_end;
    if (!PyArg_ParseTuple(args, "iddi", &in, &u, &t_end, &nt))
        return NULL;
    trike_eval *ev = NULL;
    const trike_ss *sys = NULL;
    trike_sim_ws *ws = NULL;
    trike_tf_ws *tw = NULL;
    trike_tf tf = {0};
    trike_diag d = {0};
    double *y = NULL;
    int rc = trike_eval_alloc(self->model, &ev);
    if (rc == TRIKE_OK) rc = trike_eval_at(ev, u, &sys, &d);
    if (rc == TRIKE_OK && (in < 0 || in >= sys->m)) {
        trike_eval_free(ev);
        PyErr_SetString(PyExc_ValueError, "no such input (0-based index)");
        return NULL;
    }
    if (rc == TRIKE_OK && time_grid(sys, &t_end, &nt) < 0) {
        trike_eval_free(ev);
        return NULL;
    }
    const int p = rc == TRIKE_OK ? sys->p : 0;
    npy_intp dims[2] = {nt, p};
    PyObject *ya = rc == TRIKE_OK ? PyArray_SimpleNew(2, dims, NPY_DOUBLE) : NULL, *ta = NULL;
    if (rc == TRIKE_OK && !ya)
        rc = TRIKE_ENOMEM;
    npy_intp nnt = nt;
    if (rc == TRIKE_OK && !(ta = PyArray_SimpleNew(1, &nnt, NPY_DOUBLE)))
        rc = TRIKE_ENOMEM;
    trike_step_info *si = rc == TRIKE_OK ? PyMem_Calloc((size_t)(p ? p : 1), sizeof *si) : NULL;
    if (rc == TRIKE_OK && !si)
        rc = TRIKE_ENOMEM;
    if (rc == TRIKE_OK) {
        y = PyArray_DATA((PyArrayObject *)ya);
        double *t = PyArray_DATA((PyArrayObject *)ta);
        const double h = t_end / (nt - 1);
        /* the grid as trike sim makes it: T k / (N - 1), the last exactly T */
        Py_BEGIN_ALLOW_THREADS for (int k = 0; k < nt; k++) t[k] = k == nt - 1 ? t_end : t_end * k / (nt - 1);
        rc = trike_sim_ws_alloc(&ws, sys->n, sys->m, sys->p);
        if (rc == TRIKE_OK) rc = trike_sim_discretize(sys, h, ws);
        if (rc == TRIKE_OK) rc = trike_sim_step(ws, in, nt, y);
        if (rc == TRIKE_OK) rc = trike_tf_ws_alloc(&tw, sys->n, sys->m, sys->p);
        if (rc == TRIKE_OK) rc = trike_tf_alloc(&tf, sys->n);
        for (int q = 0; rc == TRIKE_OK && q < p; q++) {
            rc = trike_tf_compute(sys, in, q, &tf, tw);
            if (rc == TRIKE_OK) rc = trike_step_info_compute(t, y + q, nt, (size_t)p, tf.dcgain, &si[q]);
            double pr, pi;
            const int kind = rc == TRIKE_OK ? trike_step_kind(&tf, &pr, &pi) : 0;
            if (rc == TRIKE_OK)
                trike_step_info_restrict(&si[q], kind, pr, pi);
        }
        Py_END_ALLOW_THREADS
    }
    PyObject *r = NULL;
    if (rc == TRIKE_OK) {
        PyObject *info = PyDict_New();
        const trike_names *on = trike_model_outputs(self->model);
        for (int q = 0; info && q < p; q++) {
            static const char *const k[] = {"final_value", "peak", "peak_time", "overshoot_pct", "undershoot_pct",
                                            "rise_time", "settling_time", "reason"};
            char why[256];
            trike_step_kind_text(si[q].kind, si[q].pole_re, si[q].pole_im, why, sizeof why);
            const double x[7] = {si[q].final_value, si[q].peak, si[q].peak_time, si[q].overshoot_pct,
                                 si[q].undershoot_pct, si[q].rise_time, si[q].settling_time};
            PyObject *v[8];
            for (int i = 0; i < 7; i++)
                v[i] = isnan(x[i]) ? Py_NewRef(Py_None) : PyFloat_FromDouble(x[i]);
            v[7] = why[0] ? text(why) : Py_NewRef(Py_None);
            PyObject *one = dict_of(8, k, v);
            if (!one || PyDict_SetItemString(info, on->name[q], one) != 0)
                Py_CLEAR(info);
            Py_XDECREF(one);
        }
        static const char *const keys[] = {"t", "y", "outputs", "step_info"};
        PyObject *v[4] = {ta, ya, names_list(on), info};
        ta = ya = NULL;
        r = dict_of(4, keys, v);
    } else {
        raise_diag(rc, &d);
    }
    Py_XDECREF(ta);
    Py_XDECREF(ya);
    PyMem_Free(si);
    trike_tf_free(&tf);
    trike_tf_ws_free(tw);
    trike_sim_ws_free(ws);
    trike_eval_free(ev);
    return r;
}

/* a time response of every output on nt samples from 0 to t_end (0: the automatic grid), as
   trike sim makes it: kind 1 an impulse on input `in` (x(0+) = B e_in), 2 a sine on it
   (amp sin(2 pi freq t)), 4 from the initial state x0 with no input */
static PyObject *m_sim(ModelObject *self, PyObject *args)
{
    int in, nt, kind;
    double u, t_end, freq, amp;
    PyObject *x0o;
    if (!PyArg_ParseTuple(args, "iddiiddO", &in, &u, &t_end, &nt, &kind, &freq, &amp, &x0o))
        return NULL;
    trike_eval *ev = NULL;
    const trike_ss *sys = NULL;
    trike_sim_ws *ws = NULL;
    trike_diag d = {0};
    int rc = trike_eval_alloc(self->model, &ev);
    if (rc == TRIKE_OK) rc = trike_eval_at(ev, u, &sys, &d);
    if (rc != TRIKE_OK) {
        trike_eval_free(ev);
        return raise_diag(rc, &d);
    }
    const char *bad = (kind != 1 && kind != 2 && kind != 4) ? "signal: impulse, sine or initial"
                      : kind != 4 && (in < 0 || in >= sys->m) ? "no such input (0-based index)"
                                                             : NULL;
    PyArrayObject *x0a = NULL;
    if (!bad && kind == 4) {
        x0a = as_doubles(x0o);
        if (!x0a) {
            trike_eval_free(ev);
            return NULL;
        }
        if (PyArray_SIZE(x0a) != sys->n)
            bad = "x0: one value per state";
        for (npy_intp i = 0; !bad && i < PyArray_SIZE(x0a); i++)
            if (!isfinite(((const double *)PyArray_DATA(x0a))[i]))
                bad = "x0: finite values";
    }
    if (!bad && time_grid(sys, &t_end, &nt) < 0) {
        Py_XDECREF(x0a);
        trike_eval_free(ev);
        return NULL;
    }
    const double h = bad ? 0.0 : t_end / (nt - 1);
    if (!bad && kind == 2 && !(freq * h <= 0.5 && freq >= 0.0 && isfinite(amp)))
        bad = "sine: the frequency must be below the grid's Nyquist frequency 1 / (2 h), the amplitude finite";
    if (bad) {
        Py_XDECREF(x0a);
        trike_eval_free(ev);
        PyErr_SetString(PyExc_ValueError, bad);
        return NULL;
    }
    const int p = sys->p, m = sys->m, n = sys->n;
    npy_intp dims[2] = {nt, p}, nnt = nt;
    PyObject *ya = PyArray_SimpleNew(2, dims, NPY_DOUBLE), *ta = PyArray_SimpleNew(1, &nnt, NPY_DOUBLE);
    double *x0 = PyMem_Calloc((size_t)n, sizeof *x0), *w = PyMem_Calloc((size_t)TRIKE_SIM_STREAM_BLOCK * (m ? m : 1), sizeof *w);
    rc = ya && ta && x0 && w ? TRIKE_OK : TRIKE_ENOMEM;
    if (rc == TRIKE_OK) {
        double *t = PyArray_DATA((PyArrayObject *)ta), *y = PyArray_DATA((PyArrayObject *)ya);
        const double *xin = x0a ? PyArray_DATA(x0a) : NULL;
        Py_BEGIN_ALLOW_THREADS for (int k = 0; k < nt; k++) t[k] = k == nt - 1 ? t_end : t_end * k / (nt - 1);
        for (int i = 0; i < n; i++)
            x0[i] = kind == 1 ? TRIKE_MAT_AT(sys->B, i, in) : kind == 4 ? xin[i] : 0.0;
        rc = trike_sim_ws_alloc(&ws, n, m, p);
        if (rc == TRIKE_OK) rc = trike_sim_discretize(sys, h, ws);
        if (rc == TRIKE_OK) rc = trike_sim_start(ws, kind == 2 ? NULL : x0);
        for (int k0 = 0; rc == TRIKE_OK && k0 < nt; k0 += TRIKE_SIM_STREAM_BLOCK) {
            const int nk = nt - k0 < TRIKE_SIM_STREAM_BLOCK ? nt - k0 : TRIKE_SIM_STREAM_BLOCK;
            if (kind == 2)
                for (int k = 0; k < nk; k++)
                    w[(size_t)k * m + in] = amp * sin(2.0 * M_PI * freq * t[k0 + k]);
            rc = trike_sim_advance(ws, kind == 2 ? w : NULL, nk, NULL, y + (size_t)k0 * p);
        }
        Py_END_ALLOW_THREADS
    }
    PyObject *r = NULL;
    if (rc == TRIKE_OK) {
        static const char *const keys[] = {"t", "y", "outputs"};
        PyObject *v[3] = {ta, ya, names_list(trike_model_outputs(self->model))};
        ta = ya = NULL;
        r = dict_of(3, keys, v);
    } else {
        raise_diag(rc, &d);
    }
    Py_XDECREF(ta);
    Py_XDECREF(ya);
    Py_XDECREF(x0a);
    PyMem_Free(x0);
    PyMem_Free(w);
    trike_sim_ws_free(ws);
    trike_eval_free(ev);
    return r;
}

/* skid and tip-over limits at u on radius R, with extra friction coefficients */
static PyObject *m_limits(ModelObject *self, PyObject *args)
{
    double u, radius;
    PyObject *muo;
    if (!PyArg_ParseTuple(args, "ddO", &u, &radius, &muo))
        return NULL;
    PyArrayObject *mua = as_doubles(muo);
    if (!mua)
        return NULL;
    const int nmu = (int)PyArray_SIZE(mua);
    if (nmu > TRIKE_LIMITS_MAX_SURFACES - 4) {
        Py_DECREF(mua);
        PyErr_SetString(PyExc_ValueError, "mu: too many surfaces");
        return NULL;
    }
    trike_limits lim;
    int rc;
    const double *mu = PyArray_DATA(mua);
    Py_BEGIN_ALLOW_THREADS rc = trike_limits_compute(self->model, u, radius, mu, nmu, &lim);
    Py_END_ALLOW_THREADS Py_DECREF(mua);
    if (rc != TRIKE_OK) {
        trike_diag d = {0};
        snprintf(d.message, sizeof d.message, "limits: %s", trike_strerror(rc));
        return raise_diag(rc, &d);
    }
    PyObject *surf = PyList_New(lim.nsurf);
    for (int k = 0; surf && k < lim.nsurf; k++) {
        static const char *const sk[] = {"surface", "mu", "skid_ay", "skid_speed", "tips_first"};
        PyObject *sv[5] = {text(lim.surface[k]), PyFloat_FromDouble(lim.mu[k]),
                           PyFloat_FromDouble(lim.skid_ay[k]), PyFloat_FromDouble(lim.skid_speed[k]),
                           PyBool_FromLong(lim.tips_first[k])};
        PyList_SET_ITEM(surf, k, dict_of(5, sk, sv));
    }
    PyObject *gains = PyDict_New();
    for (int k = 0; gains && k < lim.ninputs; k++) {
        PyObject *g = PyFloat_FromDouble(lim.yaw_gain[k]);
        PyDict_SetItemString(gains, lim.input[k], g);
        Py_XDECREF(g);
    }
#define NUM(x) PyFloat_FromDouble(x)
    static const char *const keys[] = {"speed", "radius", "surfaces", "tip_ay", "tip_speed", "tip_ay_roll",
                                       "tip_speed_roll", "roll_gradient", "steady_speed", "liftoff_ay",
                                       "liftoff_speed", "liftoff_wheel", "understeer", "kinematic_term",
                                       "characteristic_speed", "yaw_gains"};
    PyObject *v[16] = {NUM(lim.speed), NUM(lim.radius), surf, NUM(lim.tip_ay), NUM(lim.tip_speed),
                       NUM(lim.tip_ay_roll), NUM(lim.tip_speed_roll), NUM(lim.roll_gradient), NUM(lim.steady_speed),
                       NUM(lim.liftoff_ay), NUM(lim.liftoff_speed), text(lim.liftoff_wheel),
                       lim.has_understeer ? NUM(lim.understeer) : Py_NewRef(Py_None),
                       lim.has_understeer ? NUM(lim.kinematic_term) : Py_NewRef(Py_None),
                       lim.has_understeer ? NUM(lim.char_speed) : Py_NewRef(Py_None), gains};
#undef NUM
    return dict_of(16, keys, v);
}

/* a ride over a road (trike_road_parse's spec) at u on nt samples of step h */
static PyObject *m_ride(ModelObject *self, PyObject *args)
{
    const char *spec;
    double u, h;
    int nt;
    if (!PyArg_ParseTuple(args, "sddi", &spec, &u, &h, &nt))
        return NULL;
    if (!(u > 0.0) || !(h > 0.0) || nt < 2 || nt > 100000000) {
        PyErr_SetString(PyExc_ValueError, "ride: u > 0, h > 0 and 2 <= nt <= 1e8");
        return NULL;
    }
    trike_road road;
    char msg[512];
    int rc = trike_road_parse(spec, u, &road, msg, sizeof msg);
    if (rc != TRIKE_OK) {
        PyObject *m = text(msg);
        PyErr_SetObject(PyExc_ValueError, m);
        Py_XDECREF(m);
        return NULL;
    }
    trike_ride r;
    trike_diag d = {0};
    Py_BEGIN_ALLOW_THREADS rc = trike_ride_run(self->model, u, &road, h, nt, &r, &d);
    Py_END_ALLOW_THREADS trike_road_free(&road);
    if (rc != TRIKE_OK)
        return raise_diag(rc, &d);
    const int nq = r.ntravel;
    npy_intp dims[2] = {r.nt, nq};
    PyObject *trav = PyArray_SimpleNew(2, dims, NPY_DOUBLE), *tyre = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (trav && tyre) {
        memcpy(PyArray_DATA((PyArrayObject *)trav), r.travel, (size_t)r.nt * nq * sizeof(double));
        memcpy(PyArray_DATA((PyArrayObject *)tyre), r.tyre, (size_t)r.nt * nq * sizeof(double));
    }
    PyObject *wheels = PyList_New(nq), *lift = PyDict_New(), *stat = PyDict_New();
    for (int q = 0; wheels && lift && stat && q < nq; q++) {
        PyList_SET_ITEM(wheels, q, text(r.travel_name[q]));
        PyObject *a = isnan(r.lift_time[q]) ? Py_NewRef(Py_None) : PyFloat_FromDouble(r.lift_time[q]);
        PyObject *b = PyFloat_FromDouble(r.static_tyre[q]);
        PyDict_SetItemString(lift, r.travel_name[q], a);
        PyDict_SetItemString(stat, r.travel_name[q], b);
        Py_XDECREF(a);
        Py_XDECREF(b);
    }
#define NUM(x) (isnan(x) ? Py_NewRef(Py_None) : PyFloat_FromDouble(x))
    static const char *const keys[] = {"t", "road", "body", "body_acc", "body_acc_weighted", "wheels", "travel",
                                       "tyre_force", "peak_ratio", "settling_time", "peak_acc", "rms_acc",
                                       "aw_rms", "aw_rms_freq", "vdv", "comfort", "start", "lift_time",
                                       "static_tyre_load"};
    PyObject *v[19] = {double_array(r.t, r.nt), double_array(r.road, r.nt), double_array(r.body, r.nt),
                       double_array(r.acc, r.nt), double_array(r.accw, r.nt), wheels, trav, tyre,
                       NUM(r.peak_ratio), NUM(r.settling_time), NUM(r.peak_acc), NUM(r.rms_acc), NUM(r.aw_rms),
                       NUM(r.aw_rms_freq), NUM(r.vdv), text(r.comfort),
                       text(r.start_rest ? "rest" : "steady"), lift, stat};
#undef NUM
    trike_ride_free(&r);
    return dict_of(19, keys, v);
}

/* every method's result: where an item could not be made (memory, a string), the error it
   set is raised and the half-built result dropped (a list with a NULL item was returned) */
#define CHECKED(fn, selftype)                                        \
    static PyObject *fn##_checked(selftype self, PyObject *args)     \
    {                                                                \
        PyObject *r = fn(self, args);                                \
        if (r && PyErr_Occurred()) {                                 \
            Py_DECREF(r);                                            \
            return NULL;                                             \
        }                                                            \
        return r;                                                    \
    }
CHECKED(m_ss, ModelObject *)
CHECKED(m_modes, ModelObject *)
CHECKED(m_sweep, ModelObject *)
CHECKED(m_freqresp, ModelObject *)
CHECKED(m_tf, ModelObject *)
CHECKED(m_margins, ModelObject *)
CHECKED(m_step, ModelObject *)
CHECKED(m_sim, ModelObject *)
CHECKED(m_limits, ModelObject *)
CHECKED(m_ride, ModelObject *)

static PyMethodDef model_methods[] = {
    {"info", (PyCFunction)m_info, METH_NOARGS, "name, states, inputs, outputs, coords, speed, source"},
    {"ss", (PyCFunction)m_ss_checked, METH_VARARGS, "ss(u) -> (A, B, C, D, E or None)"},
    {"modes", (PyCFunction)m_modes_checked, METH_VARARGS, "modes(speeds) -> [dict per speed]"},
    {"sweep", (PyCFunction)m_sweep_checked, METH_VARARGS, "sweep(speeds, threads) -> dict"},
    {"freqresp", (PyCFunction)m_freqresp_checked, METH_VARARGS, "freqresp(in, out, w, u[, rtol]) -> dict"},
    {"tf", (PyCFunction)m_tf_checked, METH_VARARGS, "tf(in, out, u) -> dict"},
    {"margins", (PyCFunction)m_margins_checked, METH_VARARGS, "margins(in, out, u) -> dict"},
    {"step", (PyCFunction)m_step_checked, METH_VARARGS, "step(in, u, t_end, nt) -> dict"},
    {"limits", (PyCFunction)m_limits_checked, METH_VARARGS, "limits(u, radius, mu) -> dict"},
    {"sim", (PyCFunction)m_sim_checked, METH_VARARGS, "sim(in, u, t_end, nt, kind, freq, amp, x0) -> dict"},
    {"ride", (PyCFunction)m_ride_checked, METH_VARARGS, "ride(spec, u, h, nt) -> dict"},
    {NULL, NULL, 0, NULL}};

static PyTypeObject ModelType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "trike._trike.Model",
    .tp_basicsize = sizeof(ModelObject),
    .tp_dealloc = (destructor)model_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "a built trike model (use trike.load or trike.default_vehicle)",
    .tp_methods = model_methods,
};

/* d lambda / d key of every mode at u, for a model read from path (None: the default) with
   overrides: (eigenvalues, sensitivities) */
static PyObject *py_sensitivity(PyObject *self, PyObject *args)
{
    (void)self;
    const char *path, *key;
    PyObject *list;
    double u;
    if (!PyArg_ParseTuple(args, "zOsd", &path, &list, &key, &u))
        return NULL;
    trike_override *ov;
    size_t nov;
    if (overrides(list, &ov, &nov) < 0)
        return NULL;
    trike_param_deriv *pd = NULL;
    trike_model *m = NULL;
    trike_model_modes *mm = NULL;
    trike_diag d = {0};
    trike_modes_report rep;
    const trike_mat *dA = NULL;
    double complex *sens = NULL;
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = path ? trike_model_read_file(path, ov, nov, &m, &d) : trike_model_read_default(ov, nov, &m, &d);
    if (rc == TRIKE_OK) rc = trike_param_deriv_alloc(m, key, &pd, &d);
    if (rc == TRIKE_OK) rc = trike_model_modes_alloc(m, &mm);
    if (rc == TRIKE_OK) rc = trike_model_modes_at(mm, u, &rep, &d);
    if (rc == TRIKE_OK) rc = trike_param_deriv_at(pd, u, &dA, &d);
    if (rc == TRIKE_OK && !(sens = malloc((size_t)rep.modes->count * sizeof *sens)))
        rc = TRIKE_ENOMEM;
    if (rc == TRIKE_OK) rc = trike_eig_sensitivity(rep.modes, trike_model_modes_ws(mm), &dA, 1, sens);
    Py_END_ALLOW_THREADS PyObject *r = NULL;
    if (rc == TRIKE_OK) {
        const int n = rep.modes->count;
        double complex *eig = malloc((size_t)(n ? n : 1) * sizeof *eig);
        for (int i = 0; eig && i < n; i++)
            eig[i] = rep.modes->mode[i].eigenvalue;
        r = eig ? Py_BuildValue("(NN)", complex_array(eig, n), complex_array(sens, n)) : PyErr_NoMemory();
        free(eig);
    } else {
        raise_diag(rc, &d);
    }
    free(sens);
    trike_model_modes_free(mm);
    trike_model_free(m);
    trike_param_deriv_free(pd);
    PyMem_Free(ov);
    return r;
}

/* trike check: the rows of a baseline file's check */
static PyObject *py_check(PyObject *self, PyObject *args)
{
    (void)self;
    const char *path;
    PyObject *list = NULL;
    if (!PyArg_ParseTuple(args, "s|O", &path, &list))
        return NULL;
    trike_override *ov;
    size_t nov;
    if (overrides(list, &ov, &nov) < 0)
        return NULL;
    trike_check_result res;
    trike_diag d = {0};
    int rc;
    Py_BEGIN_ALLOW_THREADS rc = trike_check_run(path, ov, nov, &res, NULL, &d);
    Py_END_ALLOW_THREADS PyMem_Free(ov);
    if (rc != TRIKE_OK)
        return raise_diag(rc, &d);
    PyObject *rows = PyList_New(res.nrows);
    for (int i = 0; rows && i < res.nrows; i++) {
        const trike_check_row *w = &res.rows[i];
        static const char *const keys[] = {"name", "expected", "actual", "tolerance", "status"};
        PyObject *v[5] = {text(w->name), isnan(w->expected) ? Py_NewRef(Py_None) : PyFloat_FromDouble(w->expected),
                          isnan(w->actual) ? Py_NewRef(Py_None) : PyFloat_FromDouble(w->actual),
                          isnan(w->tolerance) ? Py_NewRef(Py_None) : PyFloat_FromDouble(w->tolerance),
                          text(w->status == TRIKE_CHECK_PASS ? "ok" : w->status == TRIKE_CHECK_FAIL ? "FAIL"
                                               : w->status == TRIKE_CHECK_MISSING ? "MISSING" : "NEW")};
        PyList_SET_ITEM(rows, i, dict_of(5, keys, v));
    }
    trike_check_free(&res);
    return rows;
}

/* a --vary grid: axes [(key, a, b, n), ...] (one or two) over speeds, for a model read
   from path (None: the default) with overrides; points in the grid's order */
static PyObject *py_vary(PyObject *self, PyObject *args)
{
    (void)self;
    const char *path;
    PyObject *list, *axo, *uo;
    int threads;
    if (!PyArg_ParseTuple(args, "zOOOi", &path, &list, &axo, &uo, &threads))
        return NULL;
    trike_vary_axis ax[TRIKE_VARY_MAX_AXES];
    memset(ax, 0, sizeof ax);
    const Py_ssize_t na = PyList_Check(axo) ? PyList_Size(axo) : -1;
    if (na < 1 || na > TRIKE_VARY_MAX_GRID || threads < 1 || threads > 64) {
        PyErr_SetString(PyExc_ValueError, "vary: one or two axes (key, first, last, n), threads 1..64");
        return NULL;
    }
    for (Py_ssize_t k = 0; k < na; k++) {
        const char *key;
        if (!PyArg_ParseTuple(PyList_GetItem(axo, k), "sddi", &key, &ax[k].a, &ax[k].b, &ax[k].n))
            return NULL;
        if (strlen(key) >= sizeof ax[k].key) {
            PyErr_SetString(PyExc_ValueError, "vary: the key is too long");
            return NULL;
        }
        snprintf(ax[k].key, sizeof ax[k].key, "%s", key);
    }
    PyArrayObject *ua = as_doubles(uo);
    if (!ua)
        return NULL;
    trike_override *ov;
    size_t nov;
    if (overrides(list, &ov, &nov) < 0) {
        Py_DECREF(ua);
        return NULL;
    }
    trike_vary v;
    trike_diag d = {0};
    trike_sweep_opts so = {threads, 10, 1e-12, 0, NULL, NULL};
    int rc;
    const double *us = PyArray_DATA(ua);
    const int ns = (int)PyArray_SIZE(ua);
    trike_model *base = NULL;
    Py_BEGIN_ALLOW_THREADS rc = path ? trike_model_read_file(path, ov, nov, &base, &d) : trike_model_read_default(ov, nov, &base, &d);
    if (rc == TRIKE_OK) rc = trike_vary_run(base, ax, (int)na, us, ns, &so, &v, &d);
    trike_model_free(base);
    Py_END_ALLOW_THREADS PyMem_Free(ov);
    Py_DECREF(ua);
    if (rc != TRIKE_OK)
        return rc == TRIKE_EINVAL && !d.message[0] ? (PyErr_SetString(PyExc_ValueError, "vary: bad axes or speeds"), NULL)
                                                   : raise_diag(rc, &d);
    PyObject *pts = PyList_New(v.npts);
    for (int i = 0; pts && i < v.npts; i++) {
        const trike_vary_point *pt = &v.pt[i];
        PyObject *vals = PyTuple_New(v.naxes), *crit = PyList_New(pt->ncrit), *un = PyList_New(pt->nunstable);
        for (int k = 0; vals && k < v.naxes; k++)
            PyTuple_SET_ITEM(vals, k, PyFloat_FromDouble(pt->value[k]));
        for (int c = 0; crit && c < pt->ncrit; c++) {
            const trike_critical *cr = &pt->crit[c];
            static const char *const ck[] = {"branch", "label", "kind", "speed", "eigenvalue"};
            PyObject *cv[5] = {PyLong_FromLong(cr->branch), text(cr->label),
                               text(trike_critical_kind_name(cr->kind)), PyFloat_FromDouble(cr->speed),
                               PyComplex_FromDoubles(creal(cr->eigenvalue), cimag(cr->eigenvalue))};
            PyList_SET_ITEM(crit, c, dict_of(5, ck, cv));
        }
        for (int q = 0; un && q < pt->nunstable; q++)
            PyList_SET_ITEM(un, q, Py_BuildValue("(dd)", pt->unstable[q][0], pt->unstable[q][1]));
        static const char *const keys[] = {"values", "onset", "critical_speeds", "unstable"};
        PyObject *vv[4] = {vals, isnan(pt->onset) ? Py_NewRef(Py_None) : PyFloat_FromDouble(pt->onset), crit, un};
        PyList_SET_ITEM(pts, i, dict_of(4, keys, vv));
    }
    trike_vary_free(&v);
    return pts;
}

CHECKED(py_sensitivity, PyObject *)
CHECKED(py_check, PyObject *)
CHECKED(py_vary, PyObject *)

static PyMethodDef module_methods[] = {
    {"load_file", py_load_file, METH_VARARGS, "load_file(path, overrides) -> Model"},
    {"load_text", py_load_text, METH_VARARGS, "load_text(text, name, overrides) -> Model"},
    {"default_vehicle", py_default_vehicle, METH_VARARGS, "default_vehicle(overrides) -> Model"},
    {"default_text", py_default_text, METH_NOARGS, "the default vehicle's YAML text"},
    {"sensitivity", py_sensitivity_checked, METH_VARARGS, "sensitivity(path or None, overrides, key, u)"},
    {"check", py_check_checked, METH_VARARGS, "check(baseline, overrides) -> rows"},
    {"vary", py_vary_checked, METH_VARARGS, "vary(path or None, overrides, axes, speeds, threads) -> points"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module_def = {PyModuleDef_HEAD_INIT, "_trike",
                                        "libtrike's C API (use the trike package)", -1, module_methods,
                                        NULL, NULL, NULL, NULL};

/* OpenBLAS on one thread, as the trike CLI runs it (tools/main.c), unless the user set
   OPENBLAS_NUM_THREADS: its threaded products round differently (a step response differed
   from the CLI's in the 17th digit), and trike's matrices are too small to gain from them.
   numpy shares the library, so this holds for numpy's products in the process too
   (docs/python.md). */
static void blas_one_thread(void)
{
    void (*set)(int);
    if (getenv("OPENBLAS_NUM_THREADS"))
        return;
    *(void **)&set = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (set)
        set(1);
}

PyMODINIT_FUNC PyInit__trike(void)
{
    import_array();
    blas_one_thread();
    if (PyType_Ready(&ModelType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module_def);
    if (!m)
        return NULL;
    ModelError = PyErr_NewExceptionWithDoc("trike.ModelError",
                                           "a model file or a computation failed: .file, .line, .column, .message",
                                           PyExc_Exception, NULL);
    Py_INCREF(&ModelType);
    if (!ModelError || PyModule_AddObject(m, "ModelError", ModelError) < 0 ||
        PyModule_AddObject(m, "Model", (PyObject *)&ModelType) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    Py_INCREF(ModelError);
    return m;
}
