// Peer for tests/bench/delaunay2d.sh: CGAL's 2D Delaunay triangulation of the points of a
// .node file (exact predicates, inexact constructions; range insertion, which sorts the
// points spatially).  Built by the script when Debian's libcgal-dev is installed.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <chrono>
#include <cstdio>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Delaunay_triangulation_2<K> DT;

int main(int argc, char **argv)
{
    if (argc != 2)
        return 2;
    FILE *f = std::fopen(argv[1], "r");
    long n = 0;
    int dim = 0;
    if (!f || std::fscanf(f, "%ld %d %*d %*d", &n, &dim) != 2 || dim != 2)
        return 1;
    std::vector<K::Point_2> pts;
    pts.reserve(n);
    for (long i = 0; i < n; i++) {
        long id;
        double x, y;
        if (std::fscanf(f, "%ld %lf %lf", &id, &x, &y) != 3)
            return 1;
        pts.emplace_back(x, y);
    }
    std::fclose(f);
    auto t0 = std::chrono::steady_clock::now();
    DT dt(pts.begin(), pts.end());
    auto t1 = std::chrono::steady_clock::now();
    std::printf("points %ld triangles %ld build %.3f s\n", n, (long)dt.number_of_faces(),
                std::chrono::duration<double>(t1 - t0).count());
    return 0;
}
