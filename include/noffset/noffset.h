/* Everything a plugin needs: #include <noffset/noffset.h> */
#ifndef NOFFSET_NOFFSET_H
#define NOFFSET_NOFFSET_H
#include "abi.h"
#include "array.h"
#include "delaunay2d.h"
#include "delaunay3d.h"
#include "host.h"
#include "mesh.h"
#include "plugin.h"
#include "predicates.h"
#endif
