/* infinite-beam native FMU, the track section of a vehicle-track co-simulation: its data and state types
 * (track.c; docs/cosimulation.md, docs/native-fmu.md).
 *
 * The section (rail elements, continuous bed or discrete supports) is stepped by Newmark's average
 * acceleration as the library's TrackSection: the step matrix A0 = K + 2/h C + 4/h^2 M (free ends) as
 * its banded Cholesky factor U (bandwidth IB_KD) on the band's unknowns (the section's DOFs in node
 * order), M as its band rows, C as a list of entries. The end FMUs' step stiffnesses K (inputs) enter by
 * the Woodbury identity with Z = A0^-1 E (E the four end DOFs), so the factor is data and never changes.
 * A wheel's force is spread over the mesh by the section's load kernel (a Chebyshev table in the
 * position within an element, the Gauss quadrature near the section's ends), the Hertz contact solved
 * with the vehicle's predictor. The data are generated (model_data.c) from cosim.export.track_export. */
#ifndef IB_TRACK_TYPES_H
#define IB_TRACK_TYPES_H

#include "frac.h"  /* (IB_STATE_BOUND) */

#define IB_KD 4  /* the band (vehicle_track.compiled.KD) */

typedef struct {
    int nb;                    /* band unknowns (= the section's DOFs) */
    const double *L, *R;       /* the factor's band rows divided by their diagonal, nb x (IB_KD + 1):
                                  L[j][t] = U(j-KD+t, j) / U(j, j), R[i][t] = U(i, i+t) / U(i, i) */
    const double *dinv;        /* 1 / diag U */
    const double *Mb;          /* M's band rows, nb x (2 IB_KD + 1): Mb[i][t] = M(i, i+t-KD) */
    int n_c_entries;           /* C's nonzeros: row ci, column cj, value cv */
    const int *ci, *cj;
    const double *cv;
    const int *pos;            /* DOF -> band unknown (n_dof) */
    int end_pos[4];            /* the band unknowns of the end DOFs: left w, phi, right w, phi */
    const double *Z;           /* A0^-1 E, nb x 4 (row-major) */
    double ZE[16];             /* E^T A0^-1 E, 4 x 4 */
    double h, length;          /* [s], [m] */
    /* the load kernel (track.load_kernel.LoadKernel) */
    int n_el, n_window, window, degree;
    double l, width, radius, local_compliance;
    const double *table;       /* (degree + 1) x window: the Chebyshev coefficients of f */
    const double *Nw;          /* 10 x 4: the element's shape functions at the Gauss points times the weights */
    const double *xi;          /* 10: the Gauss points in an element [m] */
    /* the wheels */
    int n_c;
    double x0, speed, offset[2], k_H;
    /* the irregularity: 0 none, 1 dipped joint (alpha, ramp length), 2 cosine dip (start, depth, length) */
    int irregularity;
    double x_irr, alpha, ramp_length, depth, dip_length;
    int contact_implicit, ends_implicit;
} ib_track_data;

extern const ib_track_data ib_track;

typedef struct {
    double in[IB_N_IN], out[IB_N_OUT];
    double t0;
    int64_t n_internal;
    double F[2];               /* the last contact forces [N] */
    double u[IB_NB], v[IB_NB], a[IB_NB];  /* the section's displacements, velocities, accelerations (band order) */
} ib_state;

#endif
