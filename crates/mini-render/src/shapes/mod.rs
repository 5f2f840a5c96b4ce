//! Primitives as parametric surfaces over (u, v) in [0, 1]² (`rib_geom::Surface`): each evaluates its
//! object-space position; the dicer derives tangents and normals from that (as in REYES, everything
//! reduces to a patch that can be split and diced). One file per primitive; [`quadric`] builds the seven
//! quadrics from their requests.

use rib_ast::Request;
use rib_geom::Surface;
use std::sync::Arc;

mod cone;
mod cylinder;
mod disk;
mod hyperboloid;
mod paraboloid;
pub(crate) mod patch;
pub(crate) mod polygon;
mod sphere;
mod torus;

pub(crate) use cone::Cone;
pub(crate) use cylinder::Cylinder;
pub(crate) use disk::Disk;
pub(crate) use hyperboloid::Hyperboloid;
pub(crate) use paraboloid::Paraboloid;
pub(crate) use polygon::{Quad, Triangle};
pub(crate) use sphere::Sphere;
pub(crate) use torus::Torus;

/// Makes a primitive's surface: once for the primitive, again for each instance of an object that holds it
/// and for each motion key it is blended at.
pub(crate) type Maker = Arc<dyn Fn() -> Box<dyn Surface> + Send + Sync>;

/// A maker of one surface, copied for each primitive.
fn maker<S: Surface + Copy + 'static>(s: S) -> Maker {
    Arc::new(move || Box::new(s))
}

/// The surface of a quadric request (Sphere, Cone, Cylinder, Hyperboloid, Paraboloid, Disk, Torus; RISpec
/// 3.2 "Quadrics", angles in degrees); None for any other request.
pub(crate) fn quadric(r: &Request) -> Option<Maker> {
    let f = f64::from;
    let v = |x: f32, y: f32, z: f32| crate::math::v3(f(x), f(y), f(z));
    Some(match r {
        Request::Sphere(x) => maker(Sphere::new(
            f(x.radius),
            f(x.zmin),
            f(x.zmax),
            f(x.thetamax),
        )),
        Request::Disk(x) => maker(Disk::new(f(x.height), f(x.radius), f(x.thetamax))),
        Request::Cylinder(x) => maker(Cylinder::new(
            f(x.radius),
            f(x.zmin),
            f(x.zmax),
            f(x.thetamax),
        )),
        Request::Cone(x) => maker(Cone::new(f(x.height), f(x.radius), f(x.thetamax))),
        Request::Paraboloid(x) => maker(Paraboloid::new(
            f(x.rmax),
            f(x.zmin),
            f(x.zmax),
            f(x.thetamax),
        )),
        Request::Hyperboloid(x) => maker(Hyperboloid::new(
            v(x.x1, x.y1, x.z1),
            v(x.x2, x.y2, x.z2),
            f(x.thetamax),
        )),
        Request::Torus(x) => maker(Torus::new(
            f(x.majorradius),
            f(x.minorradius),
            f(x.phimin),
            f(x.phimax),
            f(x.thetamax),
        )),
        _ => return None,
    })
}
