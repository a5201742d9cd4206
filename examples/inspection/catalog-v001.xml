<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<!-- Lets Protégé resolve the init and goal files' imports to this cell's domain and the shipped ontologies, offline. -->
<catalog prefer="public" xmlns="urn:oasis:names:tc:entity:xmlns:xml:catalog">
    <uri name="https://kitcomp.org/examples/inspection/domain" uri="inspection.owl"/>
    <uri name="https://kitcomp.org/ontologies/kitting" uri="../../ontologies/kitting.owl"/>
    <uri name="https://kitcomp.org/ontologies/soap-core" uri="../../ontologies/soap-core.owl"/>
    <uri name="https://kitcomp.org/ontologies/soap" uri="../../ontologies/soap.owl"/>
</catalog>
