//! `rib filter` with no filter over every file of `corpus/`: it writes exactly what `rib fmt` writes, with
//! the same exit status, and (for a file that parses) its output parses back to the input's typed stream.

mod common;
use common::root;

use rib_ast::Request;
use rib_cli::commands::{filter, fmt};

fn requests(bytes: &[u8]) -> Vec<Request> {
    rib_lexer::parse_bytes(bytes)
        .into_iter()
        .filter_map(|i| i.ok().map(|r| r.value))
        .collect()
}

#[test]
fn no_filter_is_rib_fmt_and_reproduces_the_typed_stream() {
    use clap::Parser;
    #[derive(Parser)]
    struct Cli {
        #[command(subcommand)]
        c: C,
    }
    #[derive(clap::Subcommand)]
    enum C {
        Filter(filter::Args),
        Fmt(fmt::Args),
    }
    let mut files: Vec<_> = std::fs::read_dir(root().join("corpus"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "rib"))
        .collect();
    files.sort();
    let mut compared = 0;
    for path in files {
        let p = path.to_string_lossy().into_owned();
        let run = |sub: &str| {
            let (mut out, mut err) = (Vec::new(), Vec::new());
            let status = match Cli::parse_from(["rib", sub, p.as_str()]).c {
                C::Filter(a) => filter::run(&a, &mut out, &mut err),
                C::Fmt(a) => fmt::run(&a, &mut out, &mut err),
            };
            (status, out, err)
        };
        let (fs, fo, fe) = run("filter");
        let (ms, mo, me) = run("fmt");
        assert_eq!((fs, &fo), (ms, &mo), "{p}: rib filter and rib fmt differ");
        assert_eq!(fe, me, "{p}: the diagnostics differ");
        if fs == rib_cli::ExitStatus::Clean {
            let input = std::fs::read(&path).unwrap();
            assert_eq!(
                requests(&fo),
                requests(&input),
                "{p}: the typed stream changed"
            );
            compared += 1;
        }
    }
    assert!(compared > 50, "only {compared} clean corpus files");
}
