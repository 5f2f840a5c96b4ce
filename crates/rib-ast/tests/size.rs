//! `Request` is moved once per request on the hot path: keep it small (large, rare requests are boxed).
#[test]
fn request_stays_small() {
    let n = std::mem::size_of::<rib_ast::Request>();
    assert!(n <= 112, "Request is {n} bytes");
}
