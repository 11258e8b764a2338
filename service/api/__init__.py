"""The HTTP service: the app factory, its routes and schemas (the contract), the problem
responses, the middleware (body limit, metrics), the OpenAPI export and the demo page."""
