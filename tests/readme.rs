//! The README's Rust example is `core/examples/readme.rs`, word for word, and it runs.

#[path = "../core/examples/readme.rs"]
mod example;

#[test]
fn the_readme_example_runs() {
    example::main().unwrap();
}

#[test]
fn the_readme_shows_the_example_as_it_is() {
    let readme = include_str!("../README.md");
    let example = include_str!("../core/examples/readme.rs");
    let start = readme
        .find("```rust\n//! The README's example")
        .expect("README: the example's code block");
    let body = &readme[start + "```rust\n".len()..];
    let end = body
        .find("```\n")
        .expect("README: the end of the example's block");
    assert_eq!(
        &body[..end],
        example,
        "README.md's example differs from core/examples/readme.rs: paste the file in"
    );
}
