// Swagger UI on the app's own schema (a file of its own: the content security policy allows no inline script).
window.addEventListener("DOMContentLoaded", () => {
  const root = document.getElementById("swagger-ui");
  window.ui = SwaggerUIBundle({ url: root.dataset.schema, dom_id: "#swagger-ui", deepLinking: true });
});
